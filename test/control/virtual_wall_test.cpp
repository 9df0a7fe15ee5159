// The virtual wall's torque profile (virtual_wall.h): zero between the margins, rising with a
// stiffness that grows linearly from zero where a margin begins to K_w at the edge, continuous in
// value and slope everywhere, the edge's stiffness beyond it, restoring on both sides.
#include "seactl/control/virtual_wall.h"

#include <gtest/gtest.h>

#include <cmath>

namespace seactl {
namespace {

// An asymmetric range, as a prescription may have it: [-0.3, 0.2], m = 0.08, K_w = 250.
const VirtualWallParams kWall{-0.3, 0.2, 0.08, 250.0};

TEST(VirtualWall, ZeroBetweenTheMarginsAndAtTheirStart) {
  const VirtualWall w(kWall);
  for (double phi : {-0.2199, -0.1, 0.0, 0.05, 0.1199}) {
    EXPECT_EQ(w.torque(phi), 0.0) << phi;
    EXPECT_EQ(w.stiffness_at(phi), 0.0) << phi;
  }
  // At the margins' start (to the rounding of -0.3 + 0.08 and 0.2 - 0.08).
  for (double phi : {-0.22, 0.12}) {
    EXPECT_NEAR(w.torque(phi), 0.0, 1e-12) << phi;
    EXPECT_NEAR(w.stiffness_at(phi), 0.0, 1e-9) << phi;
  }
}

TEST(VirtualWall, TheStiffnessRisesLinearlyToTheEdgeOnBothSides) {
  const VirtualWall w(kWall);
  const double m = 0.08, k = 250.0;
  for (double d : {0.01, 0.02, 0.04, 0.06, 0.08}) {
    // Upper side: pushes down (negative); lower side: pushes up (positive).
    EXPECT_NEAR(w.torque(0.2 - m + d), -0.5 * k * d * d / m, 1e-12) << d;
    EXPECT_NEAR(w.torque(-0.3 + m - d), 0.5 * k * d * d / m, 1e-12) << d;
    EXPECT_NEAR(w.stiffness_at(0.2 - m + d), k * d / m, 1e-9) << d;
    EXPECT_NEAR(w.stiffness_at(-0.3 + m - d), k * d / m, 1e-9) << d;
  }
  // At the edge: K_w m / 2 = 10 N m, the stiffness K_w.
  EXPECT_NEAR(w.torque(0.2), -10.0, 1e-12);
  EXPECT_NEAR(w.torque(-0.3), 10.0, 1e-12);
  EXPECT_DOUBLE_EQ(w.edge_torque(), 10.0);
  // Beyond it, the edge's stiffness: 0.01 rad past adds 2.5 N m.
  EXPECT_NEAR(w.torque(0.21), -12.5, 1e-12);
  EXPECT_NEAR(w.torque(-0.31), 12.5, 1e-12);
  EXPECT_DOUBLE_EQ(w.stiffness_at(0.25), 250.0);
}

TEST(VirtualWall, ContinuousInValueAndSlope) {
  // The slope is -stiffness_at() everywhere, by central differences of 1e-6 rad; and no step at
  // the margin's start, the edge, or anywhere on a 0.1 mrad grid across the range and beyond.
  const VirtualWall w(kWall);
  const double h = 1e-6;
  double previous = w.torque(-0.4);
  for (int i = -4000; i <= 3000; ++i) {
    const double phi = i * 1e-4;
    const double slope = (w.torque(phi + h) - w.torque(phi - h)) / (2.0 * h);
    ASSERT_NEAR(slope, -w.stiffness_at(phi), 1e-3) << phi;
    // Step across the grid: at most the largest stiffness times the step.
    const double t = w.torque(phi);
    if (i > -4000) {
      ASSERT_LE(std::abs(t - previous), 250.0 * 1e-4 + 1e-12) << phi;
    }
    previous = t;
  }
  for (double phi : {0.12, 0.2, -0.22, -0.3}) {  // the margins' starts and the edges
    EXPECT_NEAR(w.torque(phi + 1e-9), w.torque(phi - 1e-9), 1e-6) << phi;
    EXPECT_NEAR(w.stiffness_at(phi + 1e-9), w.stiffness_at(phi - 1e-9), 1e-5) << phi;
  }
}

TEST(VirtualWall, NoMarginIsNoWall) {
  const VirtualWall w({-0.3, 0.2, 0.0, 250.0});
  EXPECT_FALSE(w.active());
  EXPECT_EQ(w.torque(0.5), 0.0);
  EXPECT_EQ(w.torque(-0.5), 0.0);
  EXPECT_FALSE(VirtualWall{}.active());
}

}  // namespace
}  // namespace seactl
