#include "seactl/control/impedance_mode_detector.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "seactl/estimation/forgetting_gain.h"

namespace seactl {

const char* ImpedanceModeDetector::check(const ImpedanceModeDetectorParams& p) {
  if (!(p.sample_time > 0.0) || !std::isfinite(p.sample_time)) return "sample_time > 0";
  if (!(p.dwell_time >= 0.0) || !std::isfinite(p.dwell_time)) return "dwell_time >= 0";
  for (OperationMode m : kAllOperationModes) {
    if (m == OperationMode::kFixed) continue;
    const double k = p.stiffness[mode_index(m)];
    if (!(k > 0.0) || !std::isfinite(k)) {
      return "a positive stiffness in the resistive and passive modes (the log scale needs it)";
    }
  }
  const double kr = p.stiffness[mode_index(OperationMode::kResistive)];
  const double kp = p.stiffness[mode_index(OperationMode::kPassive)];
  // Below a factor of 1.5 the two modes are within the estimate's own scatter.
  if (!(kr >= 1.5 * kp || kp >= 1.5 * kr)) {
    return "resistive and passive stiffnesses at least a factor 1.5 apart";
  }
  if (!(p.transition.array() >= 0.0).all()) return "a transition matrix with entries >= 0";
  if (!(p.residual_noise > 0.0) || !std::isfinite(p.residual_noise)) return "residual_noise > 0";
  if (!(p.threshold > 0.0) || !std::isfinite(p.threshold)) return "threshold > 0";
  if (!(p.offset_memory >= 10.0 * p.sample_time) || !std::isfinite(p.offset_memory)) {
    return "offset_memory >= 10 T_s";
  }
  if (!(p.min_offset_samples >= 1)) return "min_offset_samples >= 1";
  if (!(p.evidence_gate >= 0.0) || !std::isfinite(p.evidence_gate)) return "evidence_gate >= 0";
  return nullptr;
}

ImpedanceModeDetector::ImpedanceModeDetector(const ImpedanceModeDetectorParams& p,
                                             OperationMode initial)
    : p_(p),
      dwell_(p.transition, static_cast<int>(std::lround(p.dwell_time / p.sample_time)), initial) {
  if (const char* why = check(p)) {
    throw std::invalid_argument(std::string("ImpedanceModeDetector: expected ") + why);
  }
  offset_forgetting_ = std::exp(-p.sample_time / p.offset_memory);
  reset(initial);
}

void ImpedanceModeDetector::reset(OperationMode initial) {
  cusum_.fill(0.0);
  offset_.fill(0.0);
  offset_weight_.fill(0.0);
  offset_samples_.fill(0);
  offset_ready_.fill(false);
  residual_.fill(0.0);
  dwell_.reset(initial);
}

void ImpedanceModeDetector::track_offsets(const AnkleImpedanceEstimator& est) noexcept {
  const Eigen::Vector3d& v = est.regressor();
  const double y = est.foot_torque();
  for (OperationMode m : {OperationMode::kResistive, OperationMode::kPassive}) {
    const std::size_t i = mode_index(m);
    const double r = y - p_.stiffness[i] * v(0) - p_.damping[i] * v(1) - p_.inertia[i] * v(2);
    residual_[i] = offset_weight_[i] > 0.0 ? r - offset_[i] : 0.0;
    offset_ready_[i] = offset_samples_[i] >= p_.min_offset_samples;
    // The weighted mean normalised by the weight so far (an unbiased restart).
    const double g = advance_forgetting_gain(offset_forgetting_, offset_weight_[i]);
    if (offset_samples_[i] < p_.min_offset_samples) ++offset_samples_[i];
    offset_[i] += g * (r - offset_[i]);
  }
}

OperationMode ImpedanceModeDetector::classify(const AnkleImpedanceEstimator& est) noexcept {
  const OperationMode current = dwell_.mode();
  const AnkleImpedanceEstimate& e = est.estimate();
  if (e.excitation == AnkleExcitation::kLocked) return OperationMode::kFixed;
  if (e.excitation != AnkleExcitation::kMoving) return current;
  const Eigen::Vector3d& dv = est.angle_deviation();
  const double dy = est.torque_deviation();
  const auto residual2 = [&](OperationMode m) {
    const std::size_t i = mode_index(m);
    const double r = dy - p_.stiffness[i] * dv(0) - p_.damping[i] * dv(1) - p_.inertia[i] * dv(2);
    return r * r;
  };
  const double scale = 1.0 / (2.0 * p_.residual_noise * p_.residual_noise);
  OperationMode best = current;
  if (current == OperationMode::kFixed) {
    // The locked ankle has no angle to model: a moving ankle leaves it for the likeliest mode.
    double best_r2 = std::numeric_limits<double>::infinity();
    for (OperationMode m : kAllOperationModes) {
      if (m == OperationMode::kFixed || !dwell_.allowed(current, m)) continue;
      const double r2 = residual2(m);
      if (r2 < best_r2) {
        best_r2 = r2;
        best = m;
      }
    }
    return best;
  }
  const std::size_t c = mode_index(current);
  if (!offset_ready_[c]) return current;  // restarted at the last switch: not ready yet
  const double e_current = residual_[c];
  double best_sum = p_.threshold;
  for (OperationMode m : kAllOperationModes) {
    const std::size_t i = mode_index(m);
    if (m == OperationMode::kFixed || m == current || !dwell_.allowed(current, m)) {
      cusum_[i] = 0.0;
      continue;
    }
    // A restarted b_j needs min_offset_samples before e_j is a prediction (the filter's
    // correlation time); its sum holds meanwhile.
    if (!offset_ready_[i]) continue;
    // How far apart the two models' predictions are on this sample (about the memory's mean).
    const double apart = (p_.stiffness[c] - p_.stiffness[i]) * dv(0) +
                         (p_.damping[c] - p_.damping[i]) * dv(1) +
                         (p_.inertia[c] - p_.inertia[i]) * dv(2);
    // Only the evidence for a softer ankle is gated: a drift never makes the stiffer model the
    // better one (its residual is the whole d tau), so a resistive ankle that barely moves
    // still takes back a false passive spell.
    const bool gated = p_.stiffness[i] < p_.stiffness[c];
    if (!gated || std::abs(apart) >= p_.evidence_gate * p_.residual_noise) {
      cusum_[i] =
          std::max(0.0, cusum_[i] + (e_current * e_current - residual_[i] * residual_[i]) * scale);
    }
    if (cusum_[i] == 0.0) {  // no change since: b_j restarts
      offset_weight_[i] = 0.0;
      offset_samples_[i] = 0;
    }
    if (cusum_[i] > best_sum) {
      best_sum = cusum_[i];
      best = m;
    }
  }
  return best;
}

OperationMode ImpedanceModeDetector::step(const AnkleImpedanceEstimator& estimator) noexcept {
  track_offsets(estimator);
  const OperationMode mode = dwell_.step(classify(estimator));
  if (dwell_.changed()) {
    cusum_.fill(0.0);  // the evidence starts afresh against the new mode
    // The new mode's offset restarts as well: it holds data from before CUSUM's change time
    // and the filter's tail of the previous ankle. Until it is ready again the detector holds
    // (no flip back on the tail: measured 3-25 ms reversals right after a switch without it).
    const std::size_t i = mode_index(mode);
    offset_weight_[i] = 0.0;
    offset_samples_[i] = 0;
  }
  return mode;
}

}  // namespace seactl
