#include "sim_run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "json_writer.h"
#include "seactl/control/srpar_controller.h"
#include "seactl/hal/sim/rotary_sim_backend.h"
#include "seactl/hal/sim/srpar_sim_backend.h"

namespace seactl::apps {
namespace {

using Clock = std::chrono::steady_clock;

bool start(hal::HardwareBackend& hw, RunSummary& s) {
  if (hw.configure_all() != hal::HalStatus::kOk || hw.activate_all() != hal::HalStatus::kOk ||
      hw.drive().enable() != hal::HalStatus::kOk) {
    s.stop_reason = "the HAL backend did not start";
    return false;
  }
  return true;
}

void stop(hal::HardwareBackend& hw) {
  hw.drive().disable();
  hw.deactivate_all();
}

bool run_srpar(const config::RunConfig& rc, RunSummary& s) {
  hal::sim::SrparSimBackend hw(*rc.srpar, rc.sim);
  SrparController controller(*rc.srpar, rc.controller);
  if (!start(hw, s)) return false;
  const auto cycles = static_cast<std::uint64_t>(std::llround(rc.loop.duration * rc.loop.rate_hz));
  const double ts = rc.sample_time();
  const bool closed_loop = rc.controller.type != "open_loop";
  std::array<std::uint64_t, 3> mode_samples{};
  OperationMode last_mode = hw.mode();
  double sq_err = 0.0, sq_track = 0.0;
  std::uint64_t detector_agrees = 0;
  s.ankle_angle_min = s.ankle_angle_max = hw.plant().ankle_angle();
  const auto t0 = Clock::now();
  for (std::uint64_t k = 0; k < cycles; ++k) {
    hal::EncoderSample enc;
    hal::PotentiometerSample pot;
    hal::DriveStatus ds;
    const hal::HalStatus se = hw.motor_encoder().read(enc);
    const hal::HalStatus sp = hw.spring_potentiometer()->read(pot);
    const hal::HalStatus sd = hw.drive().read(ds);
    if (se != hal::HalStatus::kOk || sp != hal::HalStatus::kOk || sd != hal::HalStatus::kOk) {
      ++s.hal_errors;
      s.stop_reason = std::string("sensor or drive read failed: ") +
                      std::string(hal::to_string(se != hal::HalStatus::kOk   ? se
                                                 : sp != hal::HalStatus::kOk ? sp
                                                                              : sd));
      break;
    }
    const SrparControlOutput& o =
        controller.step({static_cast<double>(k) * ts, enc.angle, pot.deflection});
    const double truth = hw.plant().spring_force();
    sq_err += (o.estimate.spring_force - truth) * (o.estimate.spring_force - truth);
    if (closed_loop) {
      const double e = o.force_reference - o.estimate.spring_force;
      sq_track += e * e;
      detector_agrees += o.mode == hw.mode() ? 1 : 0;
      s.force_limited_cycles += o.command_limited ? 1 : 0;
    }
    const double command = o.command;
    if (hw.drive().write({command}) != hal::HalStatus::kOk) {
      ++s.hal_errors;
      s.stop_reason = "the drive rejected a command";
      break;
    }
    hw.sync();

    hal::DriveStatus after;
    hw.drive().read(after);
    s.command_limited_cycles += after.command_limited ? 1 : 0;
    s.current_limited_cycles += hw.plant().current_limited() ? 1 : 0;
    s.max_abs_command = std::max(s.max_abs_command, std::abs(command));
    s.max_abs_spring_force = std::max(s.max_abs_spring_force, std::abs(hw.plant().spring_force()));
    s.max_abs_motor_velocity =
        std::max(s.max_abs_motor_velocity, std::abs(hw.plant().motor_velocity()));
    s.max_abs_current = std::max(s.max_abs_current, std::abs(hw.plant().current()));
    s.ankle_angle_min = std::min(s.ankle_angle_min, hw.plant().ankle_angle());
    s.ankle_angle_max = std::max(s.ankle_angle_max, hw.plant().ankle_angle());
    ++mode_samples[mode_index(hw.mode())];
    if (hw.mode() != last_mode) ++s.mode_changes;
    last_mode = hw.mode();
    ++s.cycles;
  }
  s.wall_time = std::chrono::duration<double>(Clock::now() - t0).count();
  stop(hw);
  s.simulated_time = static_cast<double>(s.cycles) * ts;
  if (s.cycles > 0) {
    s.force_estimate_rms_error = std::sqrt(sq_err / static_cast<double>(s.cycles));
    for (std::size_t i = 0; i < 3; ++i) {
      s.mode_fraction[i] = static_cast<double>(mode_samples[i]) / static_cast<double>(s.cycles);
    }
    if (closed_loop) {
      s.force_tracking_rms_error = std::sqrt(sq_track / static_cast<double>(s.cycles));
      s.detector_agreement =
          static_cast<double>(detector_agrees) / static_cast<double>(s.cycles);
    }
  }
  return s.stop_reason.empty();
}

bool run_rotary(const config::RunConfig& rc, RunSummary& s) {
  hal::sim::RotarySimBackend hw(*rc.rotary, rc.sim);
  s.link_inertia = rc.rotary->link_inertia;
  if (!start(hw, s)) return false;
  const auto cycles = static_cast<std::uint64_t>(std::llround(rc.loop.duration * rc.loop.rate_hz));
  const double ts = rc.sample_time();
  const auto t0 = Clock::now();
  for (std::uint64_t k = 0; k < cycles; ++k) {
    hal::EncoderSample link;
    if (hw.link_encoder()->read(link) != hal::HalStatus::kOk) {
      ++s.hal_errors;
      s.stop_reason = "link encoder read failed";
      break;
    }
    s.link_angle_estimate_max_error =
        std::max(s.link_angle_estimate_max_error, std::abs(link.angle - hw.plant().link_angle()));
    const double command = rc.controller.command.value_at(static_cast<double>(k) * ts);
    if (hw.drive().write({command}) != hal::HalStatus::kOk) {
      ++s.hal_errors;
      s.stop_reason = "the drive rejected a command";
      break;
    }
    hw.sync();
    hal::DriveStatus after;
    hw.drive().read(after);
    s.command_limited_cycles += after.command_limited ? 1 : 0;
    s.max_abs_command = std::max(s.max_abs_command, std::abs(command));
    s.link_angle_min = std::min(s.link_angle_min, hw.plant().link_angle());
    s.link_angle_max = std::max(s.link_angle_max, hw.plant().link_angle());
    s.max_abs_spring_torque =
        std::max(s.max_abs_spring_torque, std::abs(hw.plant().spring_torque()));
    ++s.cycles;
  }
  s.wall_time = std::chrono::duration<double>(Clock::now() - t0).count();
  stop(hw);
  s.simulated_time = static_cast<double>(s.cycles) * ts;
  return s.stop_reason.empty();
}

}  // namespace

bool run_simulation(const config::RunConfig& rc, RunSummary& s) {
  s.backend = rc.backend;
  s.controller = rc.controller.type;
  if (rc.srpar) {
    s.rig = "srpar";
    return run_srpar(rc, s);
  }
  s.rig = "fourbythree_joint";
  return run_rotary(rc, s);
}

std::string summary_text(const RunSummary& s) {
  std::ostringstream os;
  char line[160];
  const auto row = [&](const char* label, const std::string& value) {
    std::snprintf(line, sizeof line, "  %-34s %s\n", label, value.c_str());
    os << line;
  };
  const auto num = [](double v, const char* unit, int prec = 4) {
    char b[64];
    std::snprintf(b, sizeof b, "%.*g %s", prec, v, unit);
    return std::string(b);
  };
  os << "seactl run: " << s.rig << " on the " << s.backend << " backend, " << s.controller
     << " controller\n";
  row("cycles", std::to_string(s.cycles));
  row("simulated time", num(s.simulated_time, "s"));
  row("wall time", num(s.wall_time, "s"));
  if (s.wall_time > 0.0) row("faster than real time", num(s.simulated_time / s.wall_time, "x"));
  row("command limited by the drive", std::to_string(s.command_limited_cycles) + " cycles");
  row("HAL errors", std::to_string(s.hal_errors));
  if (s.rig == "srpar") {
    row("max |command| (motor velocity)", num(s.max_abs_command, "rad/s"));
    row("max |motor velocity|", num(s.max_abs_motor_velocity, "rad/s"));
    row("max |motor current|", num(s.max_abs_current, "A"));
    row("current limited", std::to_string(s.current_limited_cycles) + " cycles");
    row("max |spring force|", num(s.max_abs_spring_force, "N"));
    row("force estimate RMS error", num(s.force_estimate_rms_error, "N"));
    if (s.controller != "open_loop") {
      row("force tracking RMS error", num(s.force_tracking_rms_error, "N"));
      row("force law at M_u", std::to_string(s.force_limited_cycles) + " cycles");
      row("detector agrees with the patient", num(100.0 * s.detector_agreement, "%"));
    }
    row("ankle angle range", num(s.ankle_angle_min, "") + "to " + num(s.ankle_angle_max, "rad"));
    char b[96];
    std::snprintf(b, sizeof b, "fixed %.1f %%, resistive %.1f %%, passive %.1f %%",
                  100 * s.mode_fraction[0], 100 * s.mode_fraction[1], 100 * s.mode_fraction[2]);
    row("operation modes", b);
    row("mode changes", std::to_string(s.mode_changes));
  } else {
    row("link inertia J_l", num(s.link_inertia, "kg m^2"));
    row("max |command| (motor torque)", num(s.max_abs_command, "N m"));
    row("max |spring torque|", num(s.max_abs_spring_torque, "N m"));
    row("link angle range", num(s.link_angle_min, "") + "to " + num(s.link_angle_max, "rad"));
    row("link encoder max error", num(s.link_angle_estimate_max_error, "rad"));
  }
  row("result", s.stop_reason.empty() ? "completed" : "stopped: " + s.stop_reason);
  return os.str();
}

std::string summary_json(const RunSummary& s) {
  JsonWriter j;
  j.begin();
  j.key("rig").value(s.rig).key("backend").value(s.backend).key("controller").value(s.controller);
  j.key("cycles").value(static_cast<long long>(s.cycles));
  j.key("simulated_time_s").value(s.simulated_time).key("wall_time_s").value(s.wall_time);
  j.key("command_limited_cycles").value(static_cast<long long>(s.command_limited_cycles));
  j.key("hal_errors").value(static_cast<long long>(s.hal_errors));
  j.key("max_abs_command").value(s.max_abs_command);
  if (s.rig == "srpar") {
    j.key("max_abs_motor_velocity_rad_s").value(s.max_abs_motor_velocity);
    j.key("max_abs_current_a").value(s.max_abs_current);
    j.key("current_limited_cycles").value(static_cast<long long>(s.current_limited_cycles));
    j.key("max_abs_spring_force_n").value(s.max_abs_spring_force);
    j.key("force_estimate_rms_error_n").value(s.force_estimate_rms_error);
    if (s.controller != "open_loop") {
      j.key("force_tracking_rms_error_n").value(s.force_tracking_rms_error);
      j.key("force_law_limited_cycles").value(static_cast<long long>(s.force_limited_cycles));
      j.key("detector_agreement").value(s.detector_agreement);
    }
    j.key("ankle_angle_min_rad").value(s.ankle_angle_min);
    j.key("ankle_angle_max_rad").value(s.ankle_angle_max);
    j.key("mode_fraction").object();
    j.key("fixed").value(s.mode_fraction[0]).key("resistive").value(s.mode_fraction[1]);
    j.key("passive").value(s.mode_fraction[2]).end_object();
    j.key("mode_changes").value(static_cast<long long>(s.mode_changes));
  } else {
    j.key("link_inertia_kg_m2").value(s.link_inertia);
    j.key("max_abs_spring_torque_nm").value(s.max_abs_spring_torque);
    j.key("link_angle_min_rad").value(s.link_angle_min);
    j.key("link_angle_max_rad").value(s.link_angle_max);
    j.key("link_encoder_max_error_rad").value(s.link_angle_estimate_max_error);
  }
  j.key("completed").value(s.stop_reason.empty());
  j.key("stop_reason").value(s.stop_reason);
  j.end();
  return j.str();
}

}  // namespace seactl::apps
