// The simulated SRPAR against the physics it claims: the analytic transfer function derived from
// Eqs. 1-10 (seactl/model/srpar_transfer_function.h), static equilibria solved by hand, the
// current limit, and energy.
#include "seactl/hal/sim/srpar_plant.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>

#include "rig_fixtures.h"
#include "seactl/model/srpar_transfer_function.h"

namespace seactl::hal::sim {
namespace {

using PowerStage = SrparPlant::PowerStage;
constexpr double kPi = std::numbers::pi;

struct Rig {
  config::RunConfig rc = test::srpar_default();
  const SrparPlatform& platform() const { return rc.srpar->platform; }
  const Patient& patient() const { return rc.srpar->patient; }
};

/// The slowest decay rate of a transfer function's poles, ignoring poles at the origin [1/s].
double slowest_decay(const TransferFunction& tf) {
  double slowest = std::numeric_limits<double>::infinity();
  for (auto p : poly_roots(tf.den)) {
    if (std::abs(p) > 1e-6) slowest = std::min(slowest, -p.real());
  }
  return slowest;
}

/// Frequency response from the sampled motor-velocity command to the sampled spring force,
/// measured on the plant by a steady-state sinusoid and a DFT over a whole number of periods.
std::complex<double> measure_force_response(SrparPlant& plant, double f, double amplitude,
                                            double settle, int window, bool& saturated) {
  plant.reset();
  const double ts = plant.sample_time();
  const double w = 2.0 * kPi * f;
  const int n_settle = static_cast<int>(std::ceil(settle / ts));
  std::complex<double> y_sum = 0.0, u_sum = 0.0;
  saturated = false;
  for (int k = 0; k < n_settle + window; ++k) {
    const double u = amplitude * std::sin(w * k * ts);
    if (k >= n_settle) {
      const std::complex<double> e = std::exp(std::complex<double>(0.0, -w * k * ts));
      y_sum += plant.spring_force() * e;
      u_sum += u * e;
    }
    plant.step(u, 0.0, PowerStage::kVelocityLoop);
    saturated = saturated || plant.current_limited();
  }
  return y_sum / u_sum;
}

class SrparFrequencyResponse : public ::testing::TestWithParam<OperationMode> {};

TEST_P(SrparFrequencyResponse, MatchesTheAnalyticTransferFunctionWithin1Percent) {
  const OperationMode mode = GetParam();
  Rig rig;
  SrparPlant plant(rig.platform(), rig.patient(), 10);
  plant.set_mode(mode);
  const SrparLumpedModel lm = srpar_lumped_model(rig.platform(), rig.patient().mode(mode));
  const TransferFunction g = srpar_force_per_velocity_command(lm);
  const double ts = rig.platform().sample_time;
  const double settle = 15.0 / slowest_decay(g);  // e^-15 of the slowest transient left
  ASSERT_TRUE(std::isfinite(settle));
  // Frequencies on a 0.1 Hz grid, so a 10 s window holds whole periods of each.
  const double freqs[] = {0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0, 15.0, 20.0, 30.0, 50.0, 70.0, 100.0};
  double worst = 0.0, worst_f = 0.0;
  for (double f : freqs) {
    const double w = 2.0 * kPi * f;
    const std::complex<double> expected = g.sampled_zoh_response(w, ts, 4000);
    // ~20 N of force, but at most 0.2 rad/s of command change per sample: the EPOS PI's
    // K_p = 30.42 A/(rad/s) turns a larger step into a current beyond i_max at once.
    const double amplitude = std::min(20.0 / std::abs(expected), 0.2 / (w * ts));
    bool saturated = false;
    const std::complex<double> measured =
        measure_force_response(plant, f, amplitude, settle, 10000, saturated);
    ASSERT_FALSE(saturated) << "the test must stay in the linear regime at " << f << " Hz";
    const double err = std::abs(measured - expected) / std::abs(expected);
    EXPECT_LT(err, 0.01) << mode_name(mode) << " at " << f << " Hz: |G| expected "
                         << std::abs(expected) << ", measured " << std::abs(measured);
    if (err > worst) {
      worst = err;
      worst_f = f;
    }
  }
  std::printf("[ measured ] %s mode: worst complex FRF error %.3g at %.1f Hz (settle %.2f s)\n",
              std::string(mode_name(mode)).c_str(), worst, worst_f, settle);
  RecordProperty("worst_relative_error", std::to_string(worst));
}

INSTANTIATE_TEST_SUITE_P(AllModes, SrparFrequencyResponse,
                         ::testing::Values(OperationMode::kFixed, OperationMode::kResistive,
                                           OperationMode::kPassive),
                         [](const auto& p) { return std::string(mode_name(p.param)); });

TEST(SrparPlant, StaticEquilibriumUnderPatientTorque) {
  // Motor commanded to stand still; the patient pushes with tau_h. At rest the velocity PI's
  // integral holds the nut against F_s (stiffness a^2 K_t K_i), the load spring K_l against
  // F_s - tau_h/J, so F_s = (tau_h/J) / (1 + K_l (1/K_s + 1/(a^2 K_t K_i))).
  Rig rig;
  for (OperationMode mode : {OperationMode::kResistive, OperationMode::kPassive}) {
    SrparPlant plant(rig.platform(), rig.patient(), 10);
    plant.set_mode(mode);
    const SrparLumpedModel m = srpar_lumped_model(rig.platform(), rig.patient().mode(mode));
    const double tau_h = 3.0;
    for (int k = 0; k < 20000; ++k) plant.step(0.0, tau_h, PowerStage::kVelocityLoop);
    const double kpi = m.a * m.a * m.kt * m.ki;
    const double fs = (tau_h / m.jac) / (1.0 + m.k_l * (1.0 / m.ks + 1.0 / kpi));
    EXPECT_NEAR(plant.spring_force(), fs, 1e-7 * std::abs(fs)) << mode_name(mode);
    EXPECT_NEAR(plant.state()(0), -fs / kpi, 1e-7 * std::abs(fs / kpi));
    EXPECT_NEAR(plant.ankle_angle(), -fs * (1.0 / m.ks + 1.0 / kpi) / m.jac, 1e-9);
    EXPECT_NEAR(plant.motor_velocity(), 0.0, 1e-9);
    // The current that holds it: a K_t i = F_s.
    EXPECT_NEAR(plant.current(), fs / (m.a * m.kt), 1e-6);
  }
}

TEST(SrparPlant, StallsAtTheCurrentLimitAndRecoversWithoutWindup) {
  // Against the fixed ankle, a large velocity command saturates the current: the nut stalls
  // where the spring force equals the motor's limit force rho N_p K_t i_max.
  Rig rig;
  SrparPlant plant(rig.platform(), rig.patient(), 10);
  plant.set_mode(OperationMode::kFixed);
  const double a = rig.platform().motor_to_nut();
  const double stall = a * rig.platform().torque_constant * rig.platform().drive.current_limit;
  for (int k = 0; k < 3000; ++k) plant.step(100.0, 0.0, PowerStage::kVelocityLoop);
  EXPECT_TRUE(plant.current_limited());
  EXPECT_NEAR(plant.spring_force(), stall, 2e-3 * stall);
  EXPECT_NEAR(std::abs(plant.current()), rig.platform().drive.current_limit, 1e-12);
  // Command back to zero: with the integrator frozen while limited, the current leaves the
  // limit at once instead of unwinding 3 s of accumulated error.
  int limited_samples = 0;
  for (int k = 0; k < 200; ++k) {
    plant.step(0.0, 0.0, PowerStage::kVelocityLoop);
    limited_samples += plant.current_limited() ? 1 : 0;
  }
  EXPECT_LE(limited_samples, 5);
  EXPECT_LT(std::abs(plant.spring_force()), stall);
}

TEST(SrparPlant, UndampedPlantConservesEnergyWithTheDriveOff) {
  Rig rig;
  SrparPlatform p = rig.platform();
  Patient pt = rig.patient();
  p.motor_damping = 0.0;
  p.platform_damping = 0.0;
  for (auto& m : pt.modes) m.damping = 0.0;
  for (OperationMode mode : kAllOperationModes) {
    SrparPlant plant(p, pt, 10);
    plant.set_mode(mode);
    SrparPlant::State x0;
    x0 << 0.001, 0.0, 0.0, 0.0, 0.0;  // spring pre-compressed by 1 mm (320 N)
    plant.set_state(x0);
    const double e0 = plant.mechanical_energy();
    double worst = 0.0;
    for (int k = 0; k < 10000; ++k) {
      plant.step(0.0, 0.0, PowerStage::kOff);
      worst = std::max(worst, std::abs(plant.mechanical_energy() - e0) / e0);
    }
    EXPECT_LT(worst, 1e-9) << mode_name(mode);
  }
}

TEST(SrparPlant, DampedPlantNeverGainsEnergy) {
  Rig rig;
  for (OperationMode mode : kAllOperationModes) {
    SrparPlant plant(rig.platform(), rig.patient(), 10);
    plant.set_mode(mode);
    SrparPlant::State x0;
    x0 << 0.001, 0.01, 0.0, -0.02, 0.0;
    plant.set_state(x0);
    const double e0 = plant.mechanical_energy();
    double e = e0;
    // 20 s: with the drive off the slowest mode is the free nut (B_meq = 72,520 N s/m) creeping
    // against the ankle stiffness, tau = B_meq / K_l ~ 3.4 s in the passive mode.
    for (int k = 0; k < 20000; ++k) {
      plant.step(0.0, 0.0, PowerStage::kOff);
      const double e1 = plant.mechanical_energy();
      ASSERT_LE(e1, e * (1.0 + 1e-12)) << mode_name(mode) << " at sample " << k;
      e = e1;
    }
    EXPECT_LT(e, 1e-3 * e0);
  }
}

TEST(SrparPlant, SubstepsDoNotChangeTheLinearRegime) {
  // Exact discretization: while the current stays within its limit, 1 or 20 sub-steps give the
  // same trajectory up to rounding.
  Rig rig;
  SrparPlant coarse(rig.platform(), rig.patient(), 1), fine(rig.platform(), rig.patient(), 20);
  coarse.set_mode(OperationMode::kFixed);
  fine.set_mode(OperationMode::kFixed);
  for (int k = 0; k < 2000; ++k) {
    const double u = 0.5 * std::sin(2.0 * kPi * 3.0 * k * 1e-3);
    coarse.step(u, 1.0, PowerStage::kVelocityLoop);
    fine.step(u, 1.0, PowerStage::kVelocityLoop);
    ASSERT_FALSE(fine.current_limited());
  }
  EXPECT_NEAR(coarse.spring_force(), fine.spring_force(),
              1e-8 * std::abs(fine.spring_force()) + 1e-9);
}

}  // namespace
}  // namespace seactl::hal::sim
