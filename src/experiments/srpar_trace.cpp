#include "seactl/experiments/srpar_trace.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace seactl::experiments {

SrparTraceRecorder::SrparTraceRecorder(std::size_t capacity, double sample_time)
    : capacity_(capacity), ts_(sample_time) {
  SrparTrace& tr = trace_;
  for (auto* v :
       {&tr.t, &tr.force_reference, &tr.force, &tr.true_force, &tr.ankle_angle, &tr.ankle_velocity,
        &tr.desired_angle, &tr.desired_velocity, &tr.command, &tr.wall_torque}) {
    v->reserve(capacity);
  }
  tr.plant_mode.reserve(capacity);
  tr.controller_mode.reserve(capacity);
}

void SrparTraceRecorder::on_cycle(const loop::CycleRecord& r) noexcept {
  if (!r.controlled) return;
  SrparTrace& tr = trace_;
  if (tr.t.size() == capacity_) {
    ++tr.dropped;
    return;
  }
  const RigControlOutput& c = r.control;
  tr.t.push_back(static_cast<double>(r.timing.cycle) * ts_);
  tr.force_reference.push_back(c.force_reference);
  tr.force.push_back(c.spring_force);
  tr.true_force.push_back(r.truth ? r.truth->spring_force
                                  : std::numeric_limits<double>::quiet_NaN());
  tr.ankle_angle.push_back(c.angle);
  tr.ankle_velocity.push_back(c.velocity);
  tr.desired_angle.push_back(c.desired_angle);
  tr.desired_velocity.push_back(c.desired_velocity);
  tr.command.push_back(r.sample.command);
  tr.wall_torque.push_back(c.wall_torque);
  tr.plant_mode.push_back(r.truth ? r.truth->patient_mode : 0);
  tr.controller_mode.push_back(static_cast<int>(c.mode));
  tr.command_limited += c.command_limited ? 1 : 0;
  tr.reference_limited += c.reference_limited ? 1 : 0;
  tr.drive_limited += r.drive.command_limited ? 1 : 0;
  tr.max_abs_current = std::max(tr.max_abs_current, std::abs(r.drive.current));
  tr.max_abs_wall_torque = std::max(tr.max_abs_wall_torque, std::abs(c.wall_torque));
  if (r.truth) {
    tr.has_ground_truth = true;
    tr.current_limited += r.truth->current_limited ? 1 : 0;
    tr.voltage_limited += r.truth->voltage_limited ? 1 : 0;
    tr.setpoint_rate_limited += r.truth->setpoint_rate_limited ? 1 : 0;
    tr.max_i2t_load = std::max(tr.max_i2t_load, r.truth->i2t_load);
  }
}

std::vector<double> at_cycles(const SrparTrace& tr, const std::vector<double>& field, std::size_t n,
                              double ts) {
  std::vector<double> out(n, 0.0);
  for (std::size_t i = 0; i < tr.size() && i < field.size(); ++i) {
    const auto k = static_cast<std::size_t>(std::llround(tr.t[i] / ts));
    if (k >= n) break;
    out[k] = field[i];
  }
  return out;
}

}  // namespace seactl::experiments
