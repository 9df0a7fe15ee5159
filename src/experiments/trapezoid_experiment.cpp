#include "seactl/experiments/trapezoid_experiment.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "seactl/config/rotary_joint.h"
#include "seactl/control/sea_tuning_rules.h"
#include "seactl/experiments/srpar_experiments.h"
#include "seactl/hal/backends.h"
#include "seactl/model/trapezoid_trajectory.h"

namespace seactl::experiments {

void TrapezoidMetrics::on_cycle(const loop::CycleRecord& r) noexcept {
  if (!r.controlled) return;
  const RigControlOutput& c = r.control;
  const double tau = r.sample.command;
  ++f_.cycles;
  const double ep = std::abs(c.desired_angle - c.angle);
  sum_ep_ += ep;
  f_.max_abs_position_error = std::max(f_.max_abs_position_error, ep);
  sum_ev_ += std::abs(c.velocity_error);
  if (have_last_) sum_dtau_ += std::abs(tau - last_tau_);
  last_tau_ = tau;
  have_last_ = true;
  sum_tau2_ += tau * tau;
  f_.max_abs_torque = std::max(f_.max_abs_torque, std::abs(tau));
  limited_ += c.command_limited ? 1 : 0;
  if (r.truth) {
    ++truth_cycles_;
    sum_true_ep_ += std::abs(c.desired_angle - r.truth->angle);
  }
}

TrapezoidFigures TrapezoidMetrics::figures() const {
  TrapezoidFigures f = f_;
  if (f.cycles == 0) return f;
  const auto n = static_cast<double>(f.cycles);
  f.mean_abs_position_error = sum_ep_ / n;
  f.mean_abs_velocity_error = sum_ev_ / n;
  f.control_effort = f.cycles > 1 ? sum_dtau_ / (n - 1.0) : 0.0;
  f.rms_torque = std::sqrt(sum_tau2_ / n);
  f.torque_limit_fraction = static_cast<double>(limited_) / n;
  if (truth_cycles_ > 0) f.true_mean_abs_position_error = sum_true_ep_ / truth_cycles_;
  return f;
}

std::string rotary_limits_bound(const TrapezoidFigures& f, double i2t, double max_torque,
                                double torque_share, double i2t_limit) {
  std::string why;
  char b[200];
  const auto add = [&why](const char* s) {
    if (!why.empty()) why += "; ";
    why += s;
  };
  if (f.max_abs_torque > torque_share * max_torque) {
    std::snprintf(b, sizeof b, "the torque reached %.2f N m, above %.0f %% of the joint's %.1f",
                  f.max_abs_torque, 100.0 * torque_share, max_torque);
    add(b);
  }
  if (i2t > i2t_limit) {
    std::snprintf(b, sizeof b, "I2t reached %.3f, above %.2f", i2t, i2t_limit);
    add(b);
  }
  if (f.torque_limit_fraction > 0.0) {
    std::snprintf(b, sizeof b, "the PI sat at its torque limit %.1f %% of the cycles",
                  100.0 * f.torque_limit_fraction);
    add(b);
  }
  return why;
}

config::RunConfig trapezoid_config(config::RunConfig rc,
                                   const std::optional<std::filesystem::path>& payload,
                                   bool frozen) {
  if (!rc.rotary || rc.controller_type() != ControllerType::kCascade) {
    throw std::invalid_argument("trapezoid: expected a rotary-joint run file with a cascade");
  }
  prepare_experiment(rc, frozen ? "trapezoid_frozen" : "trapezoid");
  config::RotaryRig& rig = *rc.rotary;
  if (payload) {
    rig.payload = config::load_payload(*payload);
    rig.link_inertia = rig.urdf_joint.child_axis_inertia + rig.payload.axis_inertia;
  }
  rig.payload_changes.clear();
  rig.payload_change_files.clear();
  rc.controller.payload_changes.clear();
  rc.controller.payload_files.clear();
  RotaryCascadeParams& c = rc.controller.rotary.cascade;
  c.num_payload_changes = 0;
  c.gains = frozen ? GainSchedule::kFrozen : GainSchedule::kScheduled;
  c.link_inertia = rig.link_inertia;
  c.gain_link_inertia = frozen ? rig.urdf_joint.child_axis_inertia : rig.link_inertia;
  const RotaryJoint& j = rig.joint;
  const RotaryJointLinearModel m = linear_model(j, c.gain_link_inertia);
  const TuningStatus s = validate_tuning_input(m, c.velocity_crossover);
  if (s != TuningStatus::kOk) {
    throw config::ConfigError(
        payload ? payload->string() : rc.file.string(), "axis_inertia",
        "J_l = " + std::to_string(c.gain_link_inertia) + " kg m^2: " + std::string(to_string(s)));
  }
  rc.loop.duration = TrapezoidTrajectory(c.trajectory).end_time() + 0.5;
  return rc;
}

TrapezoidReport experiment_trapezoid(const config::RunConfig& base,
                                     const std::optional<std::filesystem::path>& payload,
                                     bool frozen, const run::RunHooks& hooks) {
  const config::RunConfig rc = trapezoid_config(base, payload, frozen);
  TrapezoidReport r;
  TrapezoidMetrics metrics;
  run::RunHooks h = hooks;
  h.observers.insert(h.observers.begin(), &metrics);
  r.run = hal::run_rig(rc, h);
  r.figures = metrics.figures();
  r.payload = rc.rotary->payload.name;
  r.link_inertia = rc.rotary->link_inertia;
  r.gain_link_inertia = rc.controller.rotary.cascade.gain_link_inertia;
  r.frozen = frozen;
  return r;
}

}  // namespace seactl::experiments
