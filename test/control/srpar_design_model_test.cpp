// The design model of Eq. 20-24: our reading against the physics and against the paper's own
// printed numbers (Eq. 27), and the Omega series of Sec. 3.1.1 against exact ZOH.
#include "seactl/model/srpar_design_model.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <complex>
#include <cstdio>
#include <numbers>

#include "../sim/rig_fixtures.h"

namespace seactl {
namespace {

struct Srpar {
  config::RunConfig rc = test::srpar_default();
  const SrparPlatform& p() const { return rc.srpar->platform; }
  const AnkleImpedance& mode(OperationMode m) const { return rc.srpar->patient.mode(m); }
};

TEST(SrparDesignModel, PaperReadingReproducesEq27) {
  // Eq. 27 (mode 3, passive), as printed. Two entries are garbled in the extracted text: F(2,1)
  // prints 9e-3 where every reading gives 9.1e-4 (an exponent digit lost), F(4,1) prints 9e-8
  // for -9.47e-8 (a sign lost); they are compared in magnitude to one digit.
  Srpar s;
  const SrparDiscreteModel d = srpar_discrete_model(
      srpar_design_model(s.p(), s.mode(OperationMode::kPassive), SrparDesignReading::kPaperEq27),
      s.p().sample_time, SrparDiscretization::kExactZohJoint);
  EXPECT_NEAR(d.f(0, 0), 0.822, 5e-4);
  EXPECT_NEAR(d.f(0, 1), -13.1, 0.1);  // -13.152: printed truncated, not rounded
  EXPECT_NEAR(d.f(0, 2), 2.72, 5e-3);
  EXPECT_NEAR(d.f(1, 1), 0.993, 5e-4);
  EXPECT_NEAR(d.f(1, 2), 0.001, 5e-4);
  EXPECT_NEAR(d.f(2, 2), 1.0, 1e-12);
  EXPECT_NEAR(d.f(3, 3), 1.0, 1e-12);
  EXPECT_NEAR(d.f(4, 1), -0.001, 5e-6);
  EXPECT_NEAR(std::abs(d.f(1, 0)), 9e-4, 0.5e-4);
  EXPECT_NEAR(std::abs(d.f(3, 0)), 9e-8, 0.5e-8);
  EXPECT_NEAR(d.b(0), 10.87, 5e-3);
  EXPECT_NEAR(d.b(1), 0.005, 1e-3);
  EXPECT_NEAR(d.b(2), 0.001, 1e-12);
  EXPECT_NEAR(d.b(3), 6e-6, 0.5e-6);
  EXPECT_NEAR(d.b(4), -2e-6, 0.5e-6);  // only when x_int is discretized with the plant
  std::printf(
      "[ measured ] Eq. 27 reading: F(1,1..3) = %.4f %.3f %.4f, B = %.4f %.2e %.2e %.2e "
      "%.2e\n",
      d.f(0, 0), d.f(0, 1), d.f(0, 2), d.b(0), d.b(1), d.b(2), d.b(3), d.b(4));

  // The physical reading has K_h = 20 times the paper's F_a(1,3).
  const SrparContinuousModel v = srpar_design_model(s.p(), s.mode(OperationMode::kPassive),
                                                    SrparDesignReading::kVelocitySource);
  const SrparContinuousModel pc =
      srpar_design_model(s.p(), s.mode(OperationMode::kPassive), SrparDesignReading::kPaperEq27);
  EXPECT_NEAR(v.fa(0, 2) / pc.fa(0, 2), 20.0, 1e-12);
  // The printed augmentation [F_a,k 0; C_a T_s 1] leaves B(5) = 0: Eq. 27's -2e-6 rules it out.
  const SrparDiscreteModel printed = srpar_discrete_model(
      srpar_design_model(s.p(), s.mode(OperationMode::kPassive), SrparDesignReading::kPaperEq27),
      s.p().sample_time, SrparDiscretization::kOmegaSeriesPrinted);
  EXPECT_EQ(printed.b(4), 0.0);
}

TEST(SrparDesignModel, VelocitySourceModelHasThePhysicalTransferFunction) {
  // F_s / w_m of the state-space model must be K_s/(rho N_p s) (J_l s^2 + C_l s + K_h) /
  // (J_l s^2 + C_l s + K_h + K_s J^2), the velocity-source physics (README, design model).
  Srpar s;
  for (OperationMode mode : kAllOperationModes) {
    const SrparContinuousModel m =
        srpar_design_model(s.p(), s.mode(mode), SrparDesignReading::kVelocitySource);
    const double a = s.p().motor_to_nut(), ks = s.p().spring_stiffness, j = s.p().jacobian;
    const double jl = s.p().platform_inertia + s.mode(mode).inertia;
    const double cl = s.p().platform_damping + s.mode(mode).damping;
    const double kh = s.mode(mode).stiffness;
    for (double f : {0.1, 1.0, 10.0, 100.0}) {
      const std::complex<double> sj(0.0, 2.0 * std::numbers::pi * f);
      const Eigen::Matrix4cd a_c =
          sj * Eigen::Matrix4cd::Identity() - m.fa.cast<std::complex<double>>();
      const Eigen::Vector4cd x = a_c.partialPivLu().solve(m.ba.cast<std::complex<double>>());
      const std::complex<double> model = x(1);  // F_s
      const std::complex<double> physics = ks / (a * sj) * (jl * sj * sj + cl * sj + kh) /
                                           (jl * sj * sj + cl * sj + kh + ks * j * j);
      EXPECT_LT(std::abs(model - physics) / std::abs(physics), 1e-9)
          << mode_name(mode) << " " << f << " Hz";
    }
  }
}

TEST(SrparDesignModel, OmegaSeriesAgainstExactZoh) {
  // Sec. 3.1.1's 10-term series is the ZOH Taylor series cut short. For the resistive and passive
  // modes it is exact to rounding; for the stiff fixed mode (||F_a T_s|| ~ 500 from the huge
  // K_h K_s/(rho N_p J_l)) its Ad is off by ~5e-5 relative, ten decades above rounding: exact
  // ZOH costs nothing off line, so the design uses it.
  Srpar s;
  for (OperationMode mode : kAllOperationModes) {
    const SrparContinuousModel m =
        srpar_design_model(s.p(), s.mode(mode), SrparDesignReading::kVelocitySource);
    const double h = s.p().sample_time;
    const DiscreteLinearSystem series = omega_series_discretize(m.fa, m.ba, h, 10);
    const DiscreteLinearSystem exact = zoh_discretize(m.fa, m.ba, h);
    const double ea = (series.ad - exact.ad).norm() / exact.ad.norm();
    const double eb = (series.bd - exact.bd).norm() / exact.bd.norm();
    std::printf(
        "[ measured ] %s: ||F_a T_s|| = %.3g, Omega series vs exact ZOH: Ad %.3g, Bd %.3g "
        "(relative)\n",
        std::string(mode_name(mode)).c_str(), (m.fa * h).norm(), ea, eb);
    // The README's figures: 5e-5 in the fixed mode (measured 4.99e-5, a property of the series,
    // not of rounding: +-20 %), and about 1e-15 in the others (measured 2.7e-16 .. 1.5e-15;
    // asserted below 1e-14 for other compilers' and the sanitizer build's rounding).
    if (mode == OperationMode::kFixed) {
      EXPECT_GT(ea, 4e-5);
      EXPECT_LT(ea, 6e-5);
    } else {
      EXPECT_LT(ea, 1e-14);
      EXPECT_LT(eb, 1e-14);
    }
  }
  // On a matrix with ||A h|| < 1 the remainder bound holds and is tight.
  Eigen::MatrixXd a(2, 2), b(2, 1);
  a << -3.0, 1.0, -2.0, -5.0;
  b << 0.0, 1.0;
  const double h = 0.1;
  const DiscreteLinearSystem series = omega_series_discretize(a, b, h, 4);
  const DiscreteLinearSystem exact = zoh_discretize(a, b, h);
  const double bound = omega_series_error_bound(a, h, 4);
  EXPECT_LE((series.ad - exact.ad).operatorNorm(), bound);
  EXPECT_GT((series.ad - exact.ad).operatorNorm(), 0.05 * bound);
}

}  // namespace
}  // namespace seactl
