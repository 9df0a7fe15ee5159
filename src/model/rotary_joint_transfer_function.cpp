#include "seactl/model/rotary_joint_transfer_function.h"

#include <cmath>

namespace seactl {
namespace {

Polynomial eq2_denominator(const RotaryJointLinearModel& m) {
  return {m.jl * m.jm, m.jl * m.fm + (m.jm + m.jl) * m.h, (m.jl + m.jm) * m.k + m.fm * m.h,
          m.fm * m.k};
}

}  // namespace

TransferFunction rotary_motor_velocity_per_torque(const RotaryJointLinearModel& m) {
  return {{m.jl, m.h, m.k}, eq2_denominator(m)};
}

TransferFunction rotary_link_position_per_torque(const RotaryJointLinearModel& m) {
  return {{m.h, m.k}, poly_multiply(eq2_denominator(m), Polynomial{1.0, 0.0})};
}

double rotary_antiresonance(const RotaryJointLinearModel& m) { return std::sqrt(m.k / m.jl); }

double rotary_resonance(const RotaryJointLinearModel& m) {
  return std::sqrt(m.k * (m.jl + m.jm) / (m.jl * m.jm));
}

}  // namespace seactl
