#include "seactl/experiments/detection_experiment.h"

#include <algorithm>
#include <cmath>
#include <random>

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

config::ModeSwitching draw_markov_path(const Eigen::Matrix3d& p, const DetectionSettings& s,
                                       std::uint64_t seed) {
  config::ModeSwitching ms;
  ms.type = config::ModeSwitching::Type::kSchedule;
  ms.times.push_back(0.0);
  ms.modes.push_back(s.initial);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  // Transitions strictly inside the run (one at its last instant could not be followed).
  const auto steps = static_cast<long long>(std::ceil(s.duration / s.period - 1e-9)) - 1;
  OperationMode mode = s.initial;
  for (long long k = 1; k <= steps; ++k) {
    // One transition of Eq. 36 from row theta of P (Eq. 35).
    const auto row = static_cast<Eigen::Index>(mode_index(mode));
    const double r = u(rng);
    double cumulative = 0.0;
    OperationMode next = mode;
    for (std::size_t j = 0; j < kNumOperationModes; ++j) {
      cumulative += p(row, static_cast<Eigen::Index>(j));
      if (r < cumulative) {
        next = mode_from_index(j);
        break;
      }
    }
    if (next != mode) {
      ms.times.push_back(static_cast<double>(k) * s.period);
      ms.modes.push_back(next);
      mode = next;
    }
  }
  return ms;
}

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
  rc.sim.mode_switching = draw_markov_path(rc.srpar->patient.transition_matrix, s, seed);
  rc.sim.seed = seed;
  return rc;
}

DetectionReport experiment_detection(const config::RunConfig& base, const DetectionSettings& s) {
  DetectionReport r;
  r.settings = s;
  r.stiffness_tolerance = base.controller.srpar.stiffness_tolerance;
  r.base = run_one(detection_config(base, s, 0), 0, nullptr);
  r.completed = r.base.completed;
  double agree_cycles = 0.0, cycles = 0.0, delay_sum = 0.0, k_err_sum = 0.0;
  double tau_sq = 0.0, tau_weight = 0.0;
  for (std::uint64_t i = 0; i < s.seeds; ++i) {
    const std::uint64_t seed = s.first_seed + i;
    const config::RunConfig rc = detection_config(base, s, seed);
    DetectionRun d = run_one(rc, seed, &r.last_run);
    // The same patient, the controller given the true mode.
    const config::ModeSwitching& path = rc.sim.mode_switching;
    if (path.times.size() <= SignalProfile::kMaxSteps) {
      config::RunConfig truth = rc;
      SrparControllerParams& tp = truth.controller.srpar;
      tp.mode_source = ModeSource::kSchedule;
      tp.mode_schedule = SignalProfile{};
      tp.mode_schedule.type = SignalProfile::Type::kSteps;
      tp.mode_schedule.num_steps = path.times.size();
      for (std::size_t j = 0; j < path.times.size(); ++j) {
        tp.mode_schedule.step_times[j] = path.times[j];
        tp.mode_schedule.step_values[j] = static_cast<double>(path.modes[j]);
      }
      const DetectionRun t = run_one(truth, seed, nullptr);
      d.has_true_mode_run = t.completed;
      d.true_mode_tracking_rms = t.figures.force_tracking_rms_error;
      if (t.completed && d.completed && d.true_mode_tracking_rms > 0.0) {
        const double pen = d.figures.force_tracking_rms_error / d.true_mode_tracking_rms - 1.0;
        r.tracking_penalty_mean += pen;
        r.tracking_penalty_max = std::max(r.tracking_penalty_max, pen);
        ++r.tracking_pairs;
      }
    }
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
    r.stiffness_checks_within_15_percent += f.stiffness_checks_within_15_percent;
    r.stiffness_checks_confident += f.stiffness_checks_confident;
    r.stiffness_checks_confident_off += f.stiffness_checks_confident_off;
    r.stiffness_error_1s_max = std::max(r.stiffness_error_1s_max, f.stiffness_error_1s_max);
    // The runs' torque errors weighted by their non-fixed share of the cycles.
    const double w = n * (1.0 - f.patient_mode_fraction[mode_index(OperationMode::kFixed)]);
    tau_sq += f.patient_torque_rms_error * f.patient_torque_rms_error * w;
    tau_weight += w;
    r.max_abs_true_patient_torque =
        std::max(r.max_abs_true_patient_torque, f.max_abs_true_patient_torque);
    r.switching.push_back(d);
  }
  if (r.tracking_pairs > 0) r.tracking_penalty_mean /= static_cast<double>(r.tracking_pairs);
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
