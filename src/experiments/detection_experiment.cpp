#include "seactl/experiments/detection_experiment.h"

#include <algorithm>
#include <cmath>

#include "seactl/experiments/srpar_experiments.h"
#include "seactl/hal/backends.h"

namespace seactl::experiments {
namespace {

DetectionRun run_one(const config::RunConfig& rc, std::uint64_t seed, run::RunSummary* keep) {
  run::RunSummary s = hal::run_rig(rc, {});
  DetectionRun r;
  r.seed = seed;
  r.figures = s.figures;
  r.completed = s.outcome == run::RunOutcome::kCompleted;
  if (keep) *keep = std::move(s);
  return r;
}

}  // namespace

config::RunConfig detection_config(config::RunConfig rc, const DetectionSettings& s,
                                   std::uint64_t seed) {
  prepare_experiment(rc, "detection");
  SrparControllerParams& p = rc.controller.srpar;
  p.mode_source = ModeSource::kDetector;
  p.detector_kind = s.detector;
  rc.sim.patient_voluntary_torque = s.voluntary_torque;
  if (seed == 0) return rc;  // the base file's own schedule
  rc.loop.duration = s.duration;
  p.initial_mode = s.initial;
  p.impedance_estimator.initial_stiffness = rc.srpar->patient.mode(s.initial).stiffness;
  p.impedance_estimator.initial_damping = rc.srpar->patient.mode(s.initial).damping;
  p.impedance_estimator.initial_inertia = rc.srpar->patient.mode(s.initial).inertia;
  rc.sim.mode_switching.type = config::ModeSwitching::Type::kMarkov;
  rc.sim.mode_switching.initial_mode = s.initial;
  rc.sim.mode_switching.markov_period = s.period;
  rc.sim.seed = seed;
  return rc;
}

DetectionReport experiment_detection(const config::RunConfig& base, const DetectionSettings& s) {
  DetectionReport r;
  r.settings = s;
  r.base = run_one(detection_config(base, s, 0), 0, nullptr);
  r.completed = r.base.completed;
  double agree_cycles = 0.0, cycles = 0.0, delay_sum = 0.0, k_err_sum = 0.0;
  double tau_sq = 0.0, tau_weight = 0.0;
  for (std::uint64_t i = 0; i < s.seeds; ++i) {
    const std::uint64_t seed = s.first_seed + i;
    const DetectionRun d = run_one(detection_config(base, s, seed), seed, &r.last_run);
    const loop::RunFigures& f = d.figures;
    r.completed = r.completed && d.completed;
    const double n = static_cast<double>(f.controlled_cycles);
    agree_cycles += f.detector_agreement * n;
    cycles += n;
    r.min_agreement = std::min(r.min_agreement, f.detector_agreement);
    delay_sum += f.mean_detection_delay * static_cast<double>(f.detected_switches);
    r.max_delay = std::max(r.max_delay, f.max_detection_delay);
    r.switches += f.patient_mode_changes;
    r.detected += f.detected_switches;
    for (std::size_t m = 0; m < kNumOperationModes; ++m) {
      r.mean_delay_into[m] +=
          f.mean_detection_delay_into[m] * static_cast<double>(f.detected_switches_into[m]);
      r.detected_into[m] += f.detected_switches_into[m];
    }
    r.missed += f.missed_switches;
    r.forbidden += f.forbidden_mode_changes;
    k_err_sum += f.stiffness_error_1s_mean * static_cast<double>(f.stiffness_checks);
    r.stiffness_checks += f.stiffness_checks;
    r.stiffness_error_1s_max = std::max(r.stiffness_error_1s_max, f.stiffness_error_1s_max);
    // The runs' torque errors weighted by their non-fixed share of the cycles.
    const double w = n * (1.0 - f.patient_mode_fraction[mode_index(OperationMode::kFixed)]);
    tau_sq += f.patient_torque_rms_error * f.patient_torque_rms_error * w;
    tau_weight += w;
    r.max_abs_true_patient_torque =
        std::max(r.max_abs_true_patient_torque, f.max_abs_true_patient_torque);
    r.switching.push_back(d);
  }
  r.agreement = cycles > 0.0 ? agree_cycles / cycles : 0.0;
  r.mean_delay = r.detected > 0 ? delay_sum / static_cast<double>(r.detected) : 0.0;
  for (std::size_t m = 0; m < kNumOperationModes; ++m) {
    if (r.detected_into[m] > 0) r.mean_delay_into[m] /= static_cast<double>(r.detected_into[m]);
  }
  r.stiffness_error_1s_mean =
      r.stiffness_checks > 0 ? k_err_sum / static_cast<double>(r.stiffness_checks) : 0.0;
  r.patient_torque_rms_error = tau_weight > 0.0 ? std::sqrt(tau_sq / tau_weight) : 0.0;
  return r;
}

}  // namespace seactl::experiments
