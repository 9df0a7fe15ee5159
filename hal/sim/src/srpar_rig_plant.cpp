#include "seactl/hal/sim/srpar_rig_plant.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "seactl/hal/sim/srpar_mechanics.h"
#include "seactl/model/linear_discretization.h"
#include "seactl/model/srpar_transfer_function.h"

namespace seactl::hal::sim {

SrparRigPlant::SrparRigPlant(const SrparPlatform& platform, const Patient& patient, int substeps)
    : platform_(platform),
      ts_(platform.sample_time),
      a_(platform.motor_to_nut()),
      ks_(platform.spring_stiffness),
      jac_(platform.jacobian),
      rad_per_count_(2.0 * std::numbers::pi /
                     static_cast<double>(platform.motor_encoder.counts_per_rev)),
      substeps_(substeps),
      drive_(platform) {
  if (substeps < 1) throw std::invalid_argument("SrparRigPlant: substeps must be >= 1");
  const double h = drive_.tick_time() / substeps;
  const double r = platform.winding.resistance, l = platform.winding.inductance;
  const double kt = platform.torque_constant;
  for (OperationMode m : kAllOperationModes) {
    const SrparLumpedModel lm = srpar_lumped_model(platform, patient.mode(m));
    for (bool powered : {true, false}) {
      Eigen::Matrix<double, kStates, kStates> a = Eigen::Matrix<double, kStates, kStates>::Zero();
      Eigen::Matrix<double, kStates, 2> b = Eigen::Matrix<double, kStates, 2>::Zero();
      fill_srpar_mechanics(lm, a, b);
      if (powered) {
        a(1, 4) = a_ * kt / lm.m_meq;
        a(4, 1) = -kt * a_ / l;
        a(4, 4) = -r / l;
        b(4, 0) = 1.0 / l;
      }
      const DiscreteLinearSystem d = zoh_discretize(a, b, h);
      Discrete& out = powered ? modes_[mode_index(m)].powered : modes_[mode_index(m)].open;
      out.ad = d.ad;
      out.bd = d.bd;
    }
  }
}

void SrparRigPlant::reset() {
  x_.setZero();
  drive_.reset();
  max_abs_current_ = limited_fraction_ = voltage_ = 0.0;
}

std::int64_t SrparRigPlant::counts() const {
  return static_cast<std::int64_t>(std::floor(motor_angle() / rad_per_count_));
}

void SrparRigPlant::step(double w_set, double tau_h, PowerStage stage) {
  const ModeData& d = modes_[mode_index(mode_)];
  const Discrete& sys = stage == PowerStage::kOff ? d.open : d.powered;
  Eigen::Matrix<double, 2, 1> u;
  max_abs_current_ = 0.0;
  int limited = 0;
  voltage_limited_ = setpoint_rate_limited_ = false;
  const int ticks = drive_.ticks_per_sample();
  for (int k = 0; k < ticks; ++k) {
    if (stage == PowerStage::kOff) {
      x_(4) = 0.0;
      drive_.off(0.0, counts());
      voltage_ = 0.0;
    } else {
      voltage_ = drive_.tick(w_set, x_(4), counts(), k % drive_.velocity_divider() == 0);
      limited += drive_.current_limited() ? 1 : 0;
      voltage_limited_ = voltage_limited_ || drive_.voltage_limited();
      setpoint_rate_limited_ = setpoint_rate_limited_ || drive_.setpoint_rate_limited();
    }
    u << voltage_, tau_h;
    for (int s = 0; s < substeps_; ++s) {
      x_ = sys.ad * x_ + sys.bd * u;
      max_abs_current_ = std::max(max_abs_current_, std::abs(x_(4)));
    }
  }
  limited_fraction_ = static_cast<double>(limited) / ticks;
}

double SrparRigPlant::spring_deflection() const { return x_(0) - x_(2); }
double SrparRigPlant::spring_force() const { return ks_ * spring_deflection(); }
double SrparRigPlant::motor_angle() const { return a_ * x_(0); }
double SrparRigPlant::motor_velocity() const { return a_ * x_(1); }
double SrparRigPlant::ankle_angle() const { return x_(2) / jac_; }
double SrparRigPlant::ankle_velocity() const { return x_(3) / jac_; }

}  // namespace seactl::hal::sim
