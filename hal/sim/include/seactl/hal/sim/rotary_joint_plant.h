#pragma once

#include <Eigen/Core>

#include "seactl/model/rotary_joint.h"

namespace seactl::hal::sim {

/// The FourByThree SEA joint of Ghidini et al., Eq. 1, driven by motor torque, with the model
/// mismatches of Sec. 4: Coulomb friction C_m on the motor and backlash between the harmonic
/// drive and the spring.
///
/// With delta = q - theta the spring deflection and b the backlash width, the transmitted torque
/// is  tau_s = k dz(delta) + h d(delta)/dt  while engaged (|delta| > b/2), 0 in the gap, where
/// dz is the dead zone of half-width b/2; then
///   J_m theta'' = tau_s - f_m theta' + tau - C_m sign(theta')
///   J_l q''     = -tau_s + tau_ext
/// which is Eq. 1 for b = 0, C_m = 0. Integrated by RK4 on `substeps` sub-steps per sample, with
/// stick-slip: a motor at rest stays at rest while |tau + tau_s| <= C_m, and a velocity that
/// changes sign within a sub-step is stopped there. Nothing allocates in step().
class RotaryJointPlant {
 public:
  using State = Eigen::Vector4d;  ///< [theta, theta', q, q']

  RotaryJointPlant(const RotaryJoint& joint, double link_inertia, int substeps,
                   bool coulomb_friction, bool backlash);

  void reset();
  void set_state(const State& x) {
    x_ = x;
    stuck_ = false;
  }
  const State& state() const { return x_; }
  /// At rest with the link where it is and the spring carrying `external_torque`: the motor
  /// where the deflection q - theta balances it (tau_ext / k beyond the gap's half-width), as a
  /// joint is whose link was held while a weight was hung on it.
  void rest_under(double external_torque);

  void step(double motor_torque, double external_torque);
  /// A payload mounted (or removed) at this instant: the link inertia becomes `link_inertia`
  /// and the link's angular momentum J_l q' is conserved (a rigid, instantaneous attachment).
  void set_link_inertia(double link_inertia);

  double motor_angle() const { return x_(0); }
  double motor_velocity() const { return x_(1); }
  double link_angle() const { return x_(2); }
  double link_velocity() const { return x_(3); }
  double spring_torque() const;  ///< tau_s [N m]
  bool motor_stuck() const { return stuck_; }
  double mechanical_energy() const;
  double sample_time() const { return ts_; }
  double link_inertia() const { return jl_; }

 private:
  double transmitted(const State& x) const;
  State derivative(const State& x, double tau, double tau_ext, double friction, bool stuck) const;

  double ts_, jm_, jl_, fm_, k_, h_, cm_, half_gap_;
  int substeps_;
  State x_ = State::Zero();
  bool stuck_ = false;
};

}  // namespace seactl::hal::sim
