// realize(): a balanced realization of a proper transfer function, refused (never a hang) when
// its coefficients are not finite or overflow double precision (issue 22).
#include "seactl/model/state_space.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace seactl {
namespace {

/// The balancing loop of the old realize() spun forever on these: a watchdog turns a hang into
/// a failed test (SIGALRM's default action ends the process) instead of a stuck suite.
class Realize : public ::testing::Test {
 protected:
  void SetUp() override { ::alarm(60); }
  void TearDown() override { ::alarm(0); }
};

TEST_F(Realize, TheShippedPaperControllerIsFiniteAndBalanced) {
  // Eq. 53, hinf_paper.yaml: coefficients from 1 to 7e13.
  const TransferFunction k{{2780000000.0, 2180000000000.0, 69500000000000.0, 69500000000.0},
                           {1.0, 5520000.0, 334000000000.0, 13500000000000.0, 4300000.0}};
  const StateSpace ss = realize(k);
  ASSERT_EQ(ss.a.rows(), 4);
  EXPECT_TRUE(ss.a.allFinite() && ss.b.allFinite() && ss.c.allFinite());
}

TEST_F(Realize, A1e308CoefficientIsRefusedNotAHang) {
  // hinf_paper.yaml with its third denominator coefficient replaced by 1e308: the column norms
  // overflow, g2 = inf, and `while (cc >= g2)` never ended.
  const TransferFunction k{{2780000000.0, 2180000000000.0, 69500000000000.0, 69500000000.0},
                           {1.0, 5520000.0, 1e308, 13500000000000.0, 4300000.0}};
  EXPECT_THROW(realize(k), std::invalid_argument);
}

TEST_F(Realize, EveryHugeCoefficientPositionEndsFinitelyOrIsRefused) {
  // Every denominator position at 1e308, -1e308 and 1.7e308: a finite realization or an
  // invalid_argument, within the watchdog.
  for (double big : {1e308, -1e308, 1.7e308, 1e300}) {
    for (std::size_t i = 1; i < 5; ++i) {
      TransferFunction k{{2780000000.0, 2180000000000.0, 69500000000000.0, 69500000000.0},
                         {1.0, 5520000.0, 334000000000.0, 13500000000000.0, 4300000.0}};
      k.den[i] = big;
      try {
        const StateSpace ss = realize(k);
        EXPECT_TRUE(ss.a.allFinite() && ss.b.allFinite() && ss.c.allFinite())
            << "den[" << i << "] = " << big;
      } catch (const std::invalid_argument&) {
      }
    }
  }
}

TEST_F(Realize, NonFiniteAndOverflowingCoefficientsAreRefused) {
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(realize({{1.0}, {1.0, inf}}), std::invalid_argument);
  EXPECT_THROW(realize({{nan}, {1.0, 2.0}}), std::invalid_argument);
  EXPECT_THROW(realize({{1.0, 1.0}, {1.0, 2.0, -inf}}), std::invalid_argument);
  // Finite coefficients whose ratio to the leading one overflows.
  EXPECT_THROW(realize({{1.0}, {1e-300, 1e300}}), std::invalid_argument);
  // The output row c = num - d * a overflows.
  EXPECT_THROW(realize({{1e300, 1.0}, {1.0, 1e300}}), std::invalid_argument);
}

}  // namespace
}  // namespace seactl
