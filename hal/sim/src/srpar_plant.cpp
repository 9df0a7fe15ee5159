#include "seactl/hal/sim/srpar_plant.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "seactl/hal/sim/srpar_mechanics.h"
#include "seactl/model/linear_discretization.h"
#include "seactl/model/srpar_transfer_function.h"

namespace seactl::hal::sim {

SrparPlant::SrparPlant(const SrparPlatform& platform, const Patient& patient, int substeps)
    : platform_(platform), ts_(platform.sample_time), substeps_(substeps) {
  if (substeps < 1) throw std::invalid_argument("SrparPlant: substeps must be >= 1");
  a_ = platform.motor_to_nut();
  kt_ = platform.torque_constant;
  kp_ = platform.drive.kp;
  ki_ = platform.drive.ki;
  i_max_ = platform.drive.current_limit;
  ks_ = platform.spring_stiffness;
  m_meq_ = platform.m_meq();
  jac_ = platform.jacobian;
  const double h = ts_ / substeps_;
  for (OperationMode m : kAllOperationModes) {
    const SrparLumpedModel lm = srpar_lumped_model(platform, patient.mode(m));
    ModeData& d = modes_[mode_index(m)];
    d.m_l = lm.m_l;
    d.k_l = lm.k_l;
    // Build A, B from the lumped parameters of this mode.
    for (bool sat : {false, true}) {
      Eigen::Matrix<double, 5, 5> a = Eigen::Matrix<double, 5, 5>::Zero();
      Eigen::Matrix<double, 5, 3> b = Eigen::Matrix<double, 5, 3>::Zero();
      const double ai = a_ * kt_ / lm.m_meq;  // d V_w per ampere
      fill_srpar_mechanics(lm, a, b);
      if (!sat) {
        // i = K_p (w_d - a V_w) + K_i z
        a(1, 1) += -ai * kp_ * a_;
        a(1, 4) = ai * ki_;
        b(1, 0) = ai * kp_;
        a(4, 1) = -a_;
        b(4, 0) = 1.0;
      } else {
        b(1, 2) = ai;  // i held
      }
      const DiscreteLinearSystem dl = zoh_discretize(a, b, h);
      Discrete& out = sat ? d.saturated : d.linear;
      out.ad = dl.ad;
      out.bd = dl.bd;
    }
  }
}

void SrparPlant::reset() {
  x_.setZero();
  current_ = 0.0;
  max_abs_current_ = 0.0;
  limited_fraction_ = 0.0;
}

void SrparPlant::step(double velocity_command, double patient_torque, PowerStage stage) {
  const ModeData& d = modes_[mode_index(mode_)];
  Eigen::Matrix<double, kInputs, 1> u;
  int limited = 0;
  max_abs_current_ = 0.0;
  for (int k = 0; k < substeps_; ++k) {
    if (stage == PowerStage::kOff) {
      x_(4) = 0.0;
      current_ = 0.0;
      u << velocity_command, patient_torque, 0.0;
      x_ = d.saturated.ad * x_ + d.saturated.bd * u;
      continue;
    }
    const double i_pi = kp_ * (velocity_command - a_ * x_(1)) + ki_ * x_(4);
    if (std::abs(i_pi) <= i_max_) {
      current_ = i_pi;
      u << velocity_command, patient_torque, 0.0;
      x_ = d.linear.ad * x_ + d.linear.bd * u;
    } else {
      current_ = std::copysign(i_max_, i_pi);
      ++limited;
      u << velocity_command, patient_torque, current_;
      x_ = d.saturated.ad * x_ + d.saturated.bd * u;
    }
    max_abs_current_ = std::max(max_abs_current_, std::abs(current_));
  }
  limited_fraction_ = static_cast<double>(limited) / substeps_;
}

double SrparPlant::spring_deflection() const { return x_(0) - x_(2); }
double SrparPlant::spring_force() const { return ks_ * spring_deflection(); }
double SrparPlant::motor_angle() const { return a_ * x_(0); }
double SrparPlant::motor_velocity() const { return a_ * x_(1); }
double SrparPlant::ankle_angle() const { return x_(2) / jac_; }
double SrparPlant::ankle_velocity() const { return x_(3) / jac_; }

double SrparPlant::mechanical_energy() const {
  const ModeData& d = modes_[mode_index(mode_)];
  const double dx = spring_deflection();
  return 0.5 * m_meq_ * x_(1) * x_(1) + 0.5 * d.m_l * x_(3) * x_(3) + 0.5 * ks_ * dx * dx +
         0.5 * d.k_l * x_(2) * x_(2);
}

}  // namespace seactl::hal::sim
