#include "seactl/control/mode_detector.h"

#include <cmath>
#include <numbers>

namespace seactl {

ModeDetector::ModeDetector(const ModeDetectorParams& p, OperationMode initial)
    : spec_(p.thresholds),
      transition_(p.transition),
      rho_(2.0 * std::numbers::pi * p.thresholds.cutoff_frequency * p.sample_time),
      dwell_samples_(static_cast<int>(std::lround(p.thresholds.dwell_time / p.sample_time))),
      mode_(initial),
      candidate_(initial) {}

void ModeDetector::reset(OperationMode initial) {
  wf_ = 0.0;
  last_abs_w_ = 0.0;
  mode_ = candidate_ = initial;
  candidate_count_ = 0;
  changed_ = false;
}

OperationMode ModeDetector::step(double w, double phi) {
  // Eq. 38 filters the previous sample's |w_l|.
  wf_ = (1.0 - rho_) * wf_ + rho_ * last_abs_w_;
  last_abs_w_ = std::abs(w);
  OperationMode c = mode_;
  const double a = std::abs(phi);
  if (wf_ <= spec_.fixed_max_velocity && a < spec_.angle_threshold) {
    c = OperationMode::kFixed;
  } else if (wf_ <= spec_.resistive_max_velocity && a >= spec_.angle_threshold) {
    c = OperationMode::kResistive;
  } else if (wf_ > spec_.resistive_max_velocity) {
    c = OperationMode::kPassive;
  }
  changed_ = false;
  if (transition_(static_cast<Eigen::Index>(mode_index(mode_)),
                  static_cast<Eigen::Index>(mode_index(c))) <= 0.0) {
    c = mode_;  // a jump the Markov chain does not have
  }
  if (c == mode_) {
    candidate_ = c;
    candidate_count_ = 0;
    return mode_;
  }
  if (c != candidate_) {
    candidate_ = c;
    candidate_count_ = 0;
  }
  if (++candidate_count_ > dwell_samples_) {
    mode_ = c;
    candidate_count_ = 0;
    changed_ = true;
  }
  return mode_;
}

}  // namespace seactl
