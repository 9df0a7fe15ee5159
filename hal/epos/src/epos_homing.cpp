// Homing (CiA 402 mode 6) and the plausibility check of the zero, run by the EPOS backend at
// activate(), blocking, before the loop: README, "EPOS backend", homing.
#include "seactl/hal/epos/epos_homing.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <thread>

#include "seactl/estimation/srpar_estimator.h"
#include "seactl/hal/canopen/frames.h"
#include "seactl/hal/epos/epos_backend.h"
#include "seactl/hal/epos/epos_objects.h"
#include "seactl/hal/epos/epos_startup.h"

namespace seactl::hal::epos {

using canopen::cia402::State;
using config::EposHomingMethod;
namespace cw = canopen::cia402::controlword;

namespace {

template <typename... Args>
std::string fmt(const char* f, Args... args) {
  char buf[256];
  std::snprintf(buf, sizeof(buf), f, static_cast<double>(args)...);
  return buf;
}

std::string hex4(std::uint32_t v) {
  char b[12];
  std::snprintf(b, sizeof(b), "0x%04X", static_cast<unsigned>(v));
  return b;
}

std::int64_t realtime_ns() {
  timespec ts;
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

}  // namespace

double counts_per_ankle_radian(const SrparPlatform& p) {
  return p.jacobian * p.motor_to_nut() * static_cast<double>(p.motor_encoder.counts_per_rev) /
         (2.0 * std::numbers::pi);
}

HomingPlan plan_homing(const SrparPlatform& p, const UrdfJoint& ankle, const config::EposOptions& o,
                       EposHomingMethod method) {
  const bool epos4 = o.device == config::EposDevice::kEpos4;
  const config::EposHomingOptions& h = o.homing;
  HomingPlan plan;
  const double ankle_to_motor = p.jacobian * p.motor_to_nut();  // rad of motor per rad of ankle
  const double velocity_unit = rad_per_s_per_unit(o.velocity_notation);
  const auto speed = [&](double ankle_speed) {
    return static_cast<std::uint32_t>(std::lround(ankle_speed * ankle_to_motor / velocity_unit));
  };
  plan.search_speed = speed(h.search_speed);
  plan.zero_speed = speed(h.zero_speed);
  plan.acceleration = static_cast<std::uint32_t>(
      std::lround(h.acceleration * ankle_to_motor * 60.0 / (2.0 * std::numbers::pi)));
  plan.current_threshold = static_cast<std::uint16_t>(std::lround(h.current_threshold * 1e3));
  switch (method) {
    case EposHomingMethod::kActualPosition:
      plan.method = epos4 ? kHomingActualPositionEpos4 : kHomingActualPositionEpos2;
      return plan;
    case EposHomingMethod::kNone:
      return plan;
    case EposHomingMethod::kCurrentThresholdNegative:
    case EposHomingMethod::kCurrentThresholdPositive:
      break;
  }
  const bool negative = method == EposHomingMethod::kCurrentThresholdNegative;
  plan.method = negative ? kHomingCurrentThresholdNegative : kHomingCurrentThresholdPositive;
  plan.stop_angle = h.stop_angle.value_or(negative ? ankle.lower : ankle.upper);
  if (negative ? !(plan.stop_angle < 0.0) : !(plan.stop_angle > 0.0)) {
    throw std::invalid_argument(
        "epos.homing.stop_angle: expected the " + std::string(negative ? "lower" : "upper") +
        " hard stop (" + (negative ? "below" : "above") + " neutral) for method " +
        std::string(config::to_string(method)) + ", got " + fmt("%.3f rad", plan.stop_angle));
  }
  if (h.current_threshold > p.drive.current_limit) {
    throw std::invalid_argument(
        "epos.homing.current_threshold: expected at most the drive's current limit " +
        fmt("%.1f A (platform drive.current_limit), got %.2f A", p.drive.current_limit,
            h.current_threshold));
  }
  const double per_rad = counts_per_ankle_radian(p);
  plan.home_offset = static_cast<std::int32_t>(std::lround(-plan.stop_angle * per_rad));
  plan.home_position = 0;
  // The spring against the stop until the current reaches its threshold (less what the
  // viscous friction of the search takes), read by the drive as travel.
  const double w_search = h.search_speed * ankle_to_motor;
  const double force =
      std::max(0.0, (p.torque_constant * h.current_threshold - p.motor_damping * w_search) *
                        p.motor_to_nut());
  plan.expected_error = force / p.spring_stiffness / p.jacobian;
  return plan;
}

std::string judge_home_check(const HomeReport& r, const UrdfJoint& ankle,
                             const config::EposHomeCheckOptions& o, EposHomingMethod m) {
  const std::string method = r.restored ? "the zero restored after the power cycle"
                                        : "epos.homing.method " + std::string(config::to_string(m));
  if (!(r.ankle_angle >= ankle.lower && r.ankle_angle <= ankle.upper)) {
    return fmt("home check: the ankle angle phi_l = %.3f rad (motor encoder and potentiometer) "
               "lies outside the URDF limits [%.3f, %.3f] rad",
               r.ankle_angle, ankle.lower, ankle.upper) +
           " of joint '" + ankle.name + "': the encoder's zero is wrong (" + method +
           "); home the drive, or place the platform at neutral for actual_position";
  }
  if (r.max_spring_force > o.max_rest_force) {
    return fmt(
        "home check: spring force up to %.1f N at rest, above "
        "epos.home_check.max_rest_force %.1f N: the platform is loaded (a patient "
        "pushing, a foot resting, or a spring left against a stop)",
        r.max_spring_force, o.max_rest_force);
  }
  if (r.motion > o.max_motion) {
    return fmt(
        "home check: the ankle moved %.4f rad within %.2f s, above "
        "epos.home_check.max_motion %.4f rad: the platform is not at rest",
        r.motion, o.window, o.max_motion);
  }
  return {};
}

std::string home_report_line(const HomeReport& r) {
  if (!r.done) return {};
  std::string how = r.restored ? "restored after a power cycle (actual position = the last seen)"
                               : std::string(config::to_string(r.method));
  if (r.homing_time > 0.0) how += fmt(", attained in %.3f s", r.homing_time);
  if (r.expected_error > 0.0)
    how += fmt(" (stop-contact error up to %.1f mrad)", r.expected_error * 1e3);
  char b[320];
  std::snprintf(b, sizeof(b),
                "    %-34s %s\n    %-34s phi_l %.4f rad, motion %.4f rad, max |F_s| %.1f N\n",
                "homing", how.c_str(), "home check", r.ankle_angle, r.motion, r.max_spring_force);
  return b;
}

// ------------------------------------------------------------------ the backend's sequence

void EposBackend::exchange_sync(std::uint16_t word) {
  // One cycle as sync() makes it, at configure time: RPDO1 (controlword, no velocity), SYNC,
  // our heartbeat, then this SYNC's TPDOs waited for; paced at the sample time.
  std::uint8_t d[6] = {};
  canopen::pack(d, 0, word, 2);
  controlword_ = word;
  const auto start = std::chrono::steady_clock::now();
  bus_->write(can::make_frame(canopen::kRpdoBase[0] + static_cast<canid_t>(o_.node_id), d));
  sync_time_ns_ = realtime_ns();
  if (bus_->write(canopen::encode_sync()) == can::BusStatus::kOk) answers_.on_sync(sync_time_ns_);
  ++cycle_;
  ++home_.syncs;
  if (cycle_ % heartbeat_every_ == 0) {
    bus_->write(canopen::encode_heartbeat(static_cast<std::uint8_t>(o_.master_node_id),
                                          canopen::NmtState::kOperational));
  }
  const auto wait = std::chrono::nanoseconds(window_ns_ + 50'000'000);
  while (!fresh() && std::chrono::steady_clock::now() - start < wait) {
    can::Received r;
    if (bus_->read(r, 1) == can::BusStatus::kOk) handle(r);
  }
  if (!fresh()) answers_.give_up();  // the window waited out: lost (SyncAnswers)
  if (boot_seen_) {
    throw std::runtime_error("node " + std::to_string(o_.node_id) +
                             ": the drive rebooted (boot-up message) during homing");
  }
  if (fresh()) {
    startup_misses_ = 0;
  } else if (++startup_misses_ >= 50) {
    throw std::runtime_error("node " + std::to_string(o_.node_id) +
                             ": no TPDOs answered 50 SYNCs in a row during homing");
  }
  if (!lockstep_) {
    const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(ts_ * 1e9));
    std::this_thread::sleep_until(start + period);
  }
}

void EposBackend::run_homing(const HomingPlan& plan) {
  canopen::SdoClient& s = *sdo_;
  const bool epos4 = o_.device == config::EposDevice::kEpos4;
  const std::string node = "node " + std::to_string(o_.node_id);
  canopen::execute(s, homing_writes(plan, o_.device));
  const auto set_mode = [&](std::int8_t mode) {
    s.download_u8(od::kModesOfOperation, 0, static_cast<std::uint8_t>(mode));
    const auto display = static_cast<std::int8_t>(s.upload_u32(od::kModesOfOperationDisplay, 0));
    if (display != mode) {
      throw std::runtime_error(node + ": 0x6061 shows mode " + std::to_string(display) +
                               " after 0x6060 = " + std::to_string(mode));
    }
  };
  set_mode(kModeHoming);
  enable_by_sdo();
  // Bit 4 rises with the first RPDO; the drive reports homing attained (bit 12) with target
  // reached (bit 10), or homing error (bit 13).
  const auto cycles = static_cast<std::uint64_t>(std::ceil(o_.homing.timeout / ts_));
  const std::uint16_t start_word = cw::kEnableOperation | kControlwordHomingStart;
  std::string failure;
  std::uint64_t k = 0;
  // A current-threshold drive takes any force it cannot push through for the stop: a spring
  // force above what the threshold current makes (K_t i rho N_p) means the platform was loaded
  // while homing (a patient strapped in, a foot resting), and the zero is off by F / (K_s J).
  const double force_limit =
      plan.method == kHomingCurrentThresholdNegative ||
              plan.method == kHomingCurrentThresholdPositive
          ? platform_.torque_constant * o_.homing.current_threshold * platform_.motor_to_nut()
          : 0.0;
  const LogTaperCalibration& cal = pot_->calibration();
  bool stop_requested_now = false;
  for (; k < cycles; ++k) {
    if (stop_requested()) {
      stop_requested_now = true;
      failure = node +
                ": a stop was requested (a signal) during homing: quick stop to rest, then "
                "disable voltage; the encoder's zero is not set";
      break;
    }
    exchange_sync(start_word);
    if (emergency_stop_pressed()) {
      stop_requested_now = true;
      failure = node +
                ": the emergency stop was pressed (or its circuit opened) during homing: quick "
                "stop to rest, then disable voltage; the encoder's zero is not set";
      break;
    }
    const State st = drive_state();
    const double v = std::clamp(analog_mv_ * 1e-3, 0.0, cal.supply_voltage());
    const double force = std::abs(platform_.spring_stiffness * cal.voltage_to_deflection(v));
    home_.homing_max_force = std::max(home_.homing_max_force, force);
    if (force_limit > 0.0 && force > force_limit) {
      failure = node + fmt(": homing: spring force %.0f N during the search, above the %.0f N that "
                           "epos.homing.current_threshold %.2f A pushes: the platform is loaded "
                           "(no patient may be strapped in while homing), the zero would be off "
                           "by %.1f mrad",
                           force, force_limit, o_.homing.current_threshold,
                           force / platform_.spring_stiffness / platform_.jacobian * 1e3);
      break;
    }
    if (st == State::kFault || st == State::kFaultReactionActive) {
      const std::uint16_t code = emcy_code_ != 0 ? emcy_code_ : stats_.last_emcy_code;
      failure = node + ": fault " + hex4(code) + " (" + std::string(canopen::emcy_name(code)) +
                ") during homing (method " + std::to_string(plan.method) + ")";
      break;
    }
    if (statusword_ & homing_status::kError) {
      const auto [ei, es] = error_code_object(o_.device);
      const auto code = static_cast<std::uint16_t>(s.upload_u32(ei, es));
      std::string name = "no error code";
      if (code != 0) name = std::string(canopen::emcy_name(code));
      failure = node + ": homing error (statusword " + hex4(statusword_) + ", bit 13; 0x603F " +
                hex4(code) + ", " + name + ") with method " + std::to_string(plan.method) + " (" +
                std::string(config::to_string(o_.homing.method)) + ")";
      break;
    }
    if (st == State::kOperationEnabled && (statusword_ & homing_status::kAttained) &&
        (statusword_ & homing_status::kTargetReached)) {
      break;
    }
    if (st != State::kOperationEnabled) {
      failure = node + ": the drive left operation enabled during homing (statusword " +
                hex4(statusword_) + ")";
      break;
    }
  }
  if (failure.empty() && k == cycles) {
    failure = node + ": homing not attained within epos.homing.timeout_s = " +
              fmt("%.1f s", o_.homing.timeout) + " (statusword " + hex4(statusword_) + ", method " +
              std::to_string(plan.method) + " " + std::string(config::to_string(o_.homing.method)) +
              ")";
  }
  home_.homing_time = failure.empty() ? static_cast<double>(k + 1) * ts_ : 0.0;
  if (stop_requested_now) {
    // The search may be moving the platform toward its stop: the drive's quick stop (0x6085's
    // ramp, CiA 402 transition 11) with the SYNCs going on as in the loop's own stop, for the
    // ramp from the speed it had plus 200 ms; then off (transition 12) in any case, saying
    // whether it came to rest (below the supervisor's standstill_velocity).
    const double v0 = std::abs(static_cast<double>(velocity_raw_) * velocity_scale_);
    const double ramp =
        startup_.quick_stop_deceleration > 0.0 ? v0 / startup_.quick_stop_deceleration : 1.0;
    const auto stop_cycles = static_cast<std::uint64_t>(std::ceil((ramp + 0.2) / ts_));
    double v = v0;
    for (std::uint64_t i = 0; i < stop_cycles; ++i) {
      try {
        exchange_sync(cw::kQuickStop);
      } catch (const std::exception& e) {
        failure += std::string("; during the quick stop: ") + e.what();
        break;
      }
      v = std::abs(static_cast<double>(velocity_raw_) * velocity_scale_);
    }
    failure += v < o_.standstill_velocity
                   ? fmt("; at rest (%.3f rad/s of the motor, from %.3f)", v, v0)
                   : fmt("; the motor still turned at %.3f rad/s after the quick stop's "
                         "ramp: voltage disabled",
                         v);
    s.download_u16(od::kControlword, 0, cw::kDisableVoltage);
    throw std::runtime_error(failure);
  }
  // Stop the homing (halt, bit 4 low), then back to switched on and the loop's mode.
  try {
    exchange_sync(cw::kEnableOperation | kControlwordHalt);
  } catch (const std::exception&) {
    // the failure below names the cause
  }
  s.download_u16(od::kControlword, 0, cw::kSwitchOn);
  if (!failure.empty()) {
    s.download_u16(od::kControlword, 0, cw::kDisableVoltage);
    throw std::runtime_error(failure);
  }
  statusword_ = static_cast<std::uint16_t>(s.upload_u32(od::kStatusword, 0));
  set_mode(epos4 ? kModeCyclicSynchronousVelocity : kModeProfileVelocity);
  controlword_ = cw::kSwitchOn;
  have_position_ = false;  // the counter was set by the drive: take it as it now is
}

void EposBackend::check_home(const config::EposHomeCheckOptions& o) {
  SrparEstimator estimator(platform_, 1.0);
  const auto n = static_cast<std::uint64_t>(std::max(1.0, std::round(o.window / ts_)));
  double sum = 0.0, lo = 0.0, hi = 0.0, fmax = 0.0;
  const LogTaperCalibration& cal = pot_->calibration();
  for (std::uint64_t k = 0; k < n;) {
    if (stop_requested()) {
      throw std::runtime_error("node " + std::to_string(o_.node_id) +
                               ": a stop was requested (a signal) during the home check");
    }
    exchange_sync(cw::kSwitchOn);
    // A sample the machine let come late is not one of the window's (50 in a row throw).
    if (!fresh()) continue;
    require_emergency_stop_released("during the home check");
    const double v = analog_mv_ * 1e-3;
    if (analog_mv_ <= 0 || v >= cal.supply_voltage()) {
      throw std::runtime_error(
          fmt("home check: the potentiometer reads %.3f V, at its rail "
              "(0 or %.1f V): no spring force, no ankle angle",
              v, cal.supply_voltage()));
    }
    const double angle = static_cast<double>(counts_) * encoder_.radians_per_count();
    const SrparEstimate e = estimator.estimate(angle, cal.voltage_to_deflection(v));
    sum += e.ankle_angle;
    lo = k == 0 ? e.ankle_angle : std::min(lo, e.ankle_angle);
    hi = k == 0 ? e.ankle_angle : std::max(hi, e.ankle_angle);
    fmax = std::max(fmax, std::abs(e.spring_force));
    ++k;
  }
  home_.ankle_angle = sum / static_cast<double>(n);
  home_.motion = hi - lo;
  home_.max_spring_force = fmax;
  const std::string why = judge_home_check(home_, ankle_, o, o_.homing.method);
  if (!why.empty()) throw std::runtime_error("node " + std::to_string(o_.node_id) + ": " + why);
  home_.done = true;
}

void EposBackend::home_and_check() {
  home_ = HomeReport{};
  // The switch as the first SYNC's TPDO3 showed it: homing moves the platform, and a pressed
  // emergency stop must not see it move.
  require_emergency_stop_released("before homing");
  // Start-up is not the loop: a TPDO answers its SYNC if it comes before the next one is sent
  // (the wait above), however late the machine lets it be read; the loop's window comes back
  // after.
  const std::int64_t loop_window = window_ns_;
  window_ns_ = std::max<std::int64_t>(window_ns_, 50'000'000);
  startup_misses_ = 0;
  struct Restore {
    std::int64_t& w;
    std::int64_t v;
    ~Restore() { w = v; }
  } restore_window{window_ns_, loop_window};
  // After a power cycle in a run the drive has lost its counter: it is set back to the last
  // position seen before the boot-up (actual-position homing, 0x30B0 = that position), which
  // assumes the platform did not move while the drive was off; the check then runs with the
  // restart's hold time. Otherwise the configured method.
  const bool restore = power_cycle_pending_;
  EposHomingMethod method = restore ? EposHomingMethod::kActualPosition : o_.homing.method;
  HomingPlan plan = plan_homing(platform_, ankle_, o_, method);
  if (restore) plan.home_position = position_at_power_cycle_;
  home_.method = method;
  home_.restored = restore;
  home_.expected_error = plan.expected_error;
  if (method != EposHomingMethod::kNone) run_homing(plan);
  config::EposHomeCheckOptions check = o_.home_check;
  if (restore) check.window = std::max(check.window, o_.restart_after_power_cycle.hold);
  check_home(check);
  power_cycle_pending_ = false;
}

}  // namespace seactl::hal::epos
