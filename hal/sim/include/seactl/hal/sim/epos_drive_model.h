#pragma once

#include <cstdint>

#include "seactl/model/srpar_platform.h"

namespace seactl::hal::sim {

/// The control side of a real EPOS in velocity mode, as its firmware runs it: a PI velocity
/// loop sampled at its own rate on the velocity differenced from the encoder's counts (through
/// a first-order low-pass), whose output is the current set-point, clamped to the peak current
/// or, once the I2t budget is spent, to the motor's rated current (fold-back); and a PI current
/// loop at its own, faster rate whose output is the winding voltage, clamped to the supply.
/// Both integrators use conditional integration (held while their output is clamped and the
/// error would drive it further). Decisions happen only at the drive's sample instants, as on
/// the real drive: between them the voltage is held. The set-point path is profile velocity
/// mode's (the EPOS2's PVM): each new set-point is approached at the profile acceleration
/// (0x6083/0x6084), evaluated at the velocity loop's rate. Pure arithmetic: allocation-free.
class EposDriveModel {
 public:
  EposDriveModel(const SrparPlatform& platform);

  void reset();
  /// One current-loop tick: the velocity set-point [rad/s], the winding current [A] and the
  /// encoder's count at this instant. Every `velocity_divider()`-th tick also runs the velocity
  /// loop. Returns the voltage to hold until the next tick [V].
  double tick(double velocity_setpoint, double current, std::int64_t counts, bool velocity_tick);
  /// Power stage off: integrators and filters cleared, the I2t state keeps cooling.
  void off(double current, std::int64_t counts);

  int ticks_per_sample() const { return ticks_per_sample_; }
  int velocity_divider() const { return velocity_divider_; }
  double tick_time() const { return h_; }
  double measured_velocity() const { return w_filtered_; }  ///< [rad/s]
  double current_setpoint() const { return i_ref_; }        ///< [A]
  double profiled_setpoint() const { return w_profiled_; }  ///< after PVM's ramp [rad/s]
  bool current_limited() const { return current_limited_; }
  bool voltage_limited() const { return voltage_limited_; }
  /// PVM's profile acceleration held the set-point back at the last velocity tick.
  bool setpoint_rate_limited() const { return setpoint_rate_limited_; }
  double i2t_load() const { return i2t_ / (i_rated_ * i_rated_); }
  bool folded_back() const { return folded_back_; }

 private:
  double h_, hv_, rad_per_count_;
  int ticks_per_sample_, velocity_divider_;
  double kp_i_, ki_i_, kp_v_, ki_v_, alpha_v_, v_max_, i_peak_, i_rated_, tau_th_, dw_profile_;
  double xi_i_ = 0.0, xi_v_ = 0.0, i_ref_ = 0.0, w_filtered_ = 0.0, i2t_ = 0.0;
  double w_profiled_ = 0.0;
  std::int64_t last_counts_ = 0;
  bool have_counts_ = false, current_limited_ = false, voltage_limited_ = false;
  bool folded_back_ = false, setpoint_rate_limited_ = false;
};

}  // namespace seactl::hal::sim
