#include "seactl/control/impedance_law.h"

#include <cmath>

namespace seactl {

ImpedanceLaw::ImpedanceLaw(const config::ImpedanceGains& gains, const SignalProfile& trajectory,
                           double jacobian, double effort_limit)
    : gains_(gains),
      trajectory_(trajectory),
      inv_jac_(1.0 / jacobian),
      max_force_(effort_limit / jacobian) {}

ImpedanceLaw::Output ImpedanceLaw::step(double t, double phi, double w) const {
  Output o;
  o.desired_angle = trajectory_.value_at(t);
  o.desired_velocity = trajectory_.derivative_at(t);
  const double f = inv_jac_ * (gains_.stiffness * (o.desired_angle - phi) +
                               gains_.damping * (o.desired_velocity - w));
  o.limited = std::abs(f) > max_force_;
  o.force = o.limited ? std::copysign(max_force_, f) : f;
  return o;
}

}  // namespace seactl
