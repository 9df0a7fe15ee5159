#pragma once

namespace seactl {

/// One sample of an exponentially weighted mean normalised by the weight so far: `weight`
/// becomes w_n = lambda w_(n-1) + (1 - lambda) = 1 - lambda^n (0 at a restart), and the return
/// is the gain g = (1 - lambda) / w_n of m += g (x - m), so that a restarted mean is not biased
/// towards zero. Once w_n is within 1e-12 of 1 (after about 28 memories) the division changes
/// nothing and is skipped: the gain is then off by at most 1e-12 of itself.
inline double advance_forgetting_gain(double lambda, double& weight) noexcept {
  weight = lambda * weight + (1.0 - lambda);
  return weight >= 1.0 - 1e-12 ? 1.0 - lambda : (1.0 - lambda) / weight;
}

}  // namespace seactl
