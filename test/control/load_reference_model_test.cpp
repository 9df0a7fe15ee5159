// The rig law's load reference (load_reference_model.h) against the physics it states: a
// constant torque on the ankle settles it where K_h phi_l = J F, its load rate is -K_s J w_l,
// the preview shifts the same trajectory by D samples, and a locked (fixed-mode) ankle barely
// moves.
#include "seactl/control/load_reference_model.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace seactl {
namespace {

LoadReferenceModelParams params(int preview) {
  LoadReferenceModelParams p;
  p.sample_time = 1e-3;
  p.jacobian = 0.03;
  p.spring_stiffness = 3.2e5;
  p.platform_inertia = 0.01;
  p.platform_damping = 0.1;
  p.ankle[mode_index(OperationMode::kFixed)] = {50.0, 1.0e5, 4.0e5};
  p.ankle[mode_index(OperationMode::kResistive)] = {0.08, 5.0, 200.0};
  p.ankle[mode_index(OperationMode::kPassive)] = {0.02, 0.5, 20.0};
  p.preview = preview;
  return p;
}

TEST(LoadReferenceModel, ASteadyForceSettlesTheAnkleWhereItsStiffnessHoldsIt) {
  const LoadReferenceModelParams p = params(3);
  LoadReferenceModel m(p);
  m.reset();
  // Passive ankle, 100 N held: phi_l -> J F / K_h = 0.15 rad with w_l -> 0; the load rate is
  // -K_s J w_l, integrated over time it is -K_s J phi_l.
  double integral = 0.0, peak = 0.0;
  for (int k = 0; k < 20000; ++k) {
    m.step(100.0, OperationMode::kPassive);
    integral += m.load_rate_ahead() * p.sample_time;
    peak = std::max(peak, std::abs(m.load_rate_ahead()));
  }
  const double phi = 0.03 * 100.0 / 20.0;
  EXPECT_NEAR(integral, -p.spring_stiffness * p.jacobian * phi,
              1e-3 * p.spring_stiffness * 0.03 * phi);
  EXPECT_NEAR(m.load_rate_ahead(), 0.0, 1e-9 * peak);
  EXPECT_GT(peak, 100.0);  // [N/s]: it moved (w_l up to ~1 rad/s, s_l = K_s J w_l)
  // The ankle follows the push: the load rate opposes the force's (s_l < 0 for F > 0).
  LoadReferenceModel n(p);
  n.reset();
  n.step(100.0, OperationMode::kPassive);
  n.step(100.0, OperationMode::kPassive);
  EXPECT_LT(n.load_rate_ahead(), 0.0);
}

TEST(LoadReferenceModel, ThePreviewIsTheSameTrajectoryDSamplesEarlier) {
  LoadReferenceModel m(params(3));
  m.reset();
  std::vector<double> ahead, now;
  for (int k = 0; k < 200; ++k) {
    m.step(k < 50 ? 0.0 : 80.0, OperationMode::kResistive);
    ahead.push_back(m.load_rate_ahead());
    now.push_back(m.load_rate_now());
  }
  for (std::size_t k = 3; k < ahead.size(); ++k) EXPECT_EQ(now[k], ahead[k - 3]) << k;
  EXPECT_EQ(now[0], 0.0);
}

TEST(LoadReferenceModel, ALockedAnkleBarelyMoves) {
  // The largest load rate of 0.5 s of 100 N in one mode.
  const auto peak_load_rate = [](OperationMode mode) {
    LoadReferenceModel m(params(3));
    m.reset();
    double peak = 0.0;
    for (int k = 0; k < 500; ++k) {
      m.step(100.0, mode);
      peak = std::max(peak, std::abs(m.load_rate_ahead()));
    }
    return peak;
  };
  // Table 1's fixed mode (K_h = 4e5, C_h = 1e5) against its passive one (20, 0.5): the fixed
  // ankle's load rate is a thousandth of the passive one's.
  EXPECT_LT(peak_load_rate(OperationMode::kFixed), 1e-3 * peak_load_rate(OperationMode::kPassive));
}

TEST(LoadReferenceModel, RefusesWhatItCannotModel) {
  LoadReferenceModelParams p = params(3);
  p.preview = LoadReferenceModel::kMaxPreview + 1;
  EXPECT_THROW(LoadReferenceModel{p}, std::invalid_argument);
  p = params(3);
  p.platform_inertia = 0.0;
  p.ankle[0].inertia = 0.0;
  EXPECT_THROW(LoadReferenceModel{p}, std::invalid_argument);
}

}  // namespace
}  // namespace seactl
