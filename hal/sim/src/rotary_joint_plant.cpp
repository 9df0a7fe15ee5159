#include "seactl/hal/sim/rotary_joint_plant.h"

#include <cmath>
#include <stdexcept>

namespace seactl::hal::sim {

RotaryJointPlant::RotaryJointPlant(const RotaryJoint& j, double link_inertia, int substeps,
                                   bool coulomb_friction, bool backlash)
    : ts_(j.sample_time),
      jm_(j.motor_inertia),
      jl_(link_inertia),
      fm_(j.motor_viscous),
      k_(j.spring_stiffness),
      h_(j.spring_damping),
      cm_(coulomb_friction ? j.motor_coulomb : 0.0),
      half_gap_(backlash ? 0.5 * j.backlash : 0.0),
      substeps_(substeps) {
  if (substeps < 1 || !(link_inertia > 0.0)) {
    throw std::invalid_argument("RotaryJointPlant: substeps >= 1 and link inertia > 0 required");
  }
}

void RotaryJointPlant::reset() {
  x_.setZero();
  stuck_ = false;
}

void RotaryJointPlant::rest_under(double external_torque) {
  // Link at rest: J_l q'' = -tau_s + tau_ext = 0, tau_s = k (delta -+ b / 2), delta = q - theta.
  double delta = external_torque / k_;
  if (external_torque > 0.0) delta += half_gap_;
  if (external_torque < 0.0) delta -= half_gap_;
  x_ << x_(2) - delta, 0.0, x_(2), 0.0;
  stuck_ = false;
}

void RotaryJointPlant::set_link_inertia(double link_inertia) {
  if (!(link_inertia > 0.0)) throw std::invalid_argument("RotaryJointPlant: link inertia > 0");
  x_(3) *= jl_ / link_inertia;
  jl_ = link_inertia;
}

double RotaryJointPlant::transmitted(const State& x) const {
  const double delta = x(2) - x(0);
  if (delta > half_gap_) return k_ * (delta - half_gap_) + h_ * (x(3) - x(1));
  if (delta < -half_gap_) return k_ * (delta + half_gap_) + h_ * (x(3) - x(1));
  return 0.0;
}

double RotaryJointPlant::spring_torque() const { return transmitted(x_); }

RotaryJointPlant::State RotaryJointPlant::derivative(const State& x, double tau, double tau_ext,
                                                     double friction, bool stuck) const {
  const double ts = transmitted(x);
  State d;
  d(0) = stuck ? 0.0 : x(1);
  d(1) = stuck ? 0.0 : (ts - fm_ * x(1) + tau + friction) / jm_;
  d(2) = x(3);
  d(3) = (-ts + tau_ext) / jl_;
  return d;
}

void RotaryJointPlant::step(double tau, double tau_ext) {
  const double h = ts_ / substeps_;
  for (int n = 0; n < substeps_; ++n) {
    double friction = 0.0;
    if (cm_ > 0.0) {
      if (stuck_ || x_(1) == 0.0) {
        const double drive = tau + transmitted(x_);  // torque trying to move the motor
        if (std::abs(drive) <= cm_) {
          stuck_ = true;
          x_(1) = 0.0;
        } else {
          stuck_ = false;
          friction = -std::copysign(cm_, drive);
        }
      } else {
        friction = -std::copysign(cm_, x_(1));
      }
    }
    const double v0 = x_(1);
    const State k1 = derivative(x_, tau, tau_ext, friction, stuck_);
    const State k2 = derivative(x_ + 0.5 * h * k1, tau, tau_ext, friction, stuck_);
    const State k3 = derivative(x_ + 0.5 * h * k2, tau, tau_ext, friction, stuck_);
    const State k4 = derivative(x_ + h * k3, tau, tau_ext, friction, stuck_);
    x_ += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    // Friction held against the old direction would push the motor through zero: stop it there.
    if (cm_ > 0.0 && !stuck_ && v0 != 0.0 && v0 * x_(1) < 0.0) {
      x_(1) = 0.0;
      stuck_ = true;
    }
  }
}

double RotaryJointPlant::mechanical_energy() const {
  const double delta = x_(2) - x_(0);
  double d = 0.0;
  if (delta > half_gap_) d = delta - half_gap_;
  if (delta < -half_gap_) d = delta + half_gap_;
  return 0.5 * jm_ * x_(1) * x_(1) + 0.5 * jl_ * x_(3) * x_(3) + 0.5 * k_ * d * d;
}

}  // namespace seactl::hal::sim
