#include "seactl/control/impedance_law.h"

#include <cmath>

namespace seactl {

ImpedanceLaw::ImpedanceLaw(const ImpedanceLawParams& p)
    : gains_(p.gains),
      trajectory_(p.trajectory),
      inv_jac_(1.0 / p.jacobian),
      max_force_(p.effort_limit / p.jacobian) {}

ImpedanceLaw::Output ImpedanceLaw::step(double t, double phi, double w) const {
  Output o;
  o.desired_angle = trajectory_.value_at(t);
  o.desired_velocity = trajectory_.derivative_at(t);
  const double f = inv_jac_ * (gains_.stiffness * (o.desired_angle - phi) +
                               gains_.damping * (o.desired_velocity - w));
  o.limited = std::abs(f) > max_force_;
  o.force = o.limited ? std::copysign(max_force_, f) : f;
  o.damping_force = o.limited ? 0.0 : inv_jac_ * gains_.damping * (o.desired_velocity - w);
  return o;
}

ImpedanceLaw::Output ImpedanceLaw::step_from(double t, double phi, double w, double start, double b,
                                             double b_rate) const {
  Output o;
  const double target = trajectory_.value_at(t);
  o.desired_angle = (1.0 - b) * start + b * target;
  o.desired_velocity = b_rate * (target - start) + b * trajectory_.derivative_at(t);
  const double f = inv_jac_ * (gains_.stiffness * (o.desired_angle - phi) +
                               gains_.damping * (o.desired_velocity - w));
  o.limited = std::abs(f) > max_force_;
  o.force = o.limited ? std::copysign(max_force_, f) : f;
  o.damping_force = o.limited ? 0.0 : inv_jac_ * gains_.damping * (o.desired_velocity - w);
  return o;
}

}  // namespace seactl
