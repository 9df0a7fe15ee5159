#pragma once

#include "seactl/model/transfer_function.h"

namespace seactl {

/// Linear parameters of Eq. 1 of Ghidini et al. (Coulomb friction neglected, as for Eq. 2).
struct RotaryJointLinearModel {
  double jm;  ///< J_m
  double jl;  ///< J_l
  double fm;  ///< f_m
  double k;   ///< k
  double h;   ///< h
};

/// Eq. 2: motor velocity per motor torque,
///   (J_l s^2 + h s + k) / (J_l J_m s^3 + (J_l f_m + (J_m + J_l) h) s^2 + ((J_l + J_m) k + f_m h) s
///   + f_m k).
TransferFunction rotary_motor_velocity_per_torque(const RotaryJointLinearModel& m);

/// Eq. 3 with its garbled numerator read as "h s + k" (README, errata): link position per torque,
///   (h s + k) / (s (J_l J_m s^3 + ...)).
TransferFunction rotary_link_position_per_torque(const RotaryJointLinearModel& m);

/// Undamped antiresonance sqrt(k/J_l) and resonance sqrt(k (J_l + J_m)/(J_l J_m)) [rad/s].
double rotary_antiresonance(const RotaryJointLinearModel& m);
double rotary_resonance(const RotaryJointLinearModel& m);

}  // namespace seactl
