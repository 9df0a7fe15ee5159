// The simulated SRPAR against the physics it claims: the analytic transfer function derived from
// Eqs. 1-10 (seactl/model/srpar_transfer_function.h), static equilibria solved by hand, the
// current limit, and energy.
#include "seactl/hal/sim/srpar_plant.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>

#include "rig_fixtures.h"
#include "seactl/model/srpar_transfer_function.h"
#include "seactl/model/state_space.h"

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

/// The SRPAR with the EPOS velocity PI written from Newton's laws directly, in physical
/// coordinates, without the lumped model of srpar_transfer_function.h (an independent
/// derivation to check the lumping against). State [x_w, v_w, phi_l, w_l, z], input w_m^d:
///   nut (Eqs. 1-2):  M_meq dv_w = rho N_p K_t i - B_meq v_w - F_s,  the motor at phi_m = rho N_p
///   x_w EPOS PI (Eq. 3): i = K_p (w_d - rho N_p v_w) + K_i z,  dz = w_d - rho N_p v_w spring: F_s
///   = K_s (x_w - J phi_l) ankle (Eq. 4):   (J_plat + J_h) dw_l = J F_s - (C_plat + C_h) w_l - K_h
///   phi_l
/// with M_meq and B_meq summed here from the parts of Table 1 (nut, pulley, motor).
StateSpace srpar_from_newton(const SrparPlatform& p, const AnkleImpedance& h) {
  const double rho = 2.0 * kPi / p.screw_lead, a = rho * p.pulley_ratio;
  const double m = p.nut_mass + rho * rho * p.pulley_inertia + a * a * p.motor_inertia;
  const double b = p.nut_damping + rho * rho * p.pulley_damping + a * a * p.motor_damping;
  const double jl = p.platform_inertia + h.inertia, cl = p.platform_damping + h.damping;
  const double ks = p.spring_stiffness, jac = p.jacobian;
  const double kt = p.torque_constant, kp = p.drive.kp, ki = p.drive.ki;
  StateSpace ss;
  ss.a = Eigen::MatrixXd::Zero(5, 5);
  ss.b = Eigen::VectorXd::Zero(5);
  ss.c = Eigen::RowVectorXd::Zero(5);
  ss.a(0, 1) = 1.0;
  ss.a(1, 0) = -ks / m;
  ss.a(1, 1) = (-a * kt * kp * a - b) / m;
  ss.a(1, 2) = ks * jac / m;
  ss.a(1, 4) = a * kt * ki / m;
  ss.b(1) = a * kt * kp / m;
  ss.a(2, 3) = 1.0;
  ss.a(3, 0) = jac * ks / jl;
  ss.a(3, 2) = (-jac * ks * jac - h.stiffness) / jl;
  ss.a(3, 3) = -cl / jl;
  ss.a(4, 1) = -a;
  ss.b(4) = 1.0;
  ss.c(0) = ks;
  ss.c(2) = -ks * jac;
  return ss;
}

std::complex<double> continuous_response(const StateSpace& ss, double w) {
  const Eigen::Index n = ss.a.rows();
  const Eigen::MatrixXcd m = std::complex<double>(0.0, w) * Eigen::MatrixXcd::Identity(n, n) -
                             ss.a.cast<std::complex<double>>();
  return (ss.c.cast<std::complex<double>>() *
          m.partialPivLu().solve(ss.b.cast<std::complex<double>>()))(0) +
         ss.d;
}

/// The sampled-data response of a continuous model (ZOH in, sampled out) by the aliasing sum
/// (1/T) sum_k G(j w_k) H0(j w_k), w_k = w + 2 pi k / T, H0(s) = (1 - e^{-sT}) / s, on G from
/// the state space directly: the exact ZOH near z = 1 would amplify the rounding of e^{A T}.
std::complex<double> sampled_response(const StateSpace& ss, double w, double ts, int terms) {
  std::complex<double> sum = 0.0;
  for (int k = -terms; k <= terms; ++k) {
    const double wk = w + 2.0 * kPi * k / ts;
    const std::complex<double> s(0.0, wk);
    sum += continuous_response(ss, wk) * (1.0 - std::exp(-s * ts)) / s;
  }
  return sum / ts;
}

TEST(SrparLumpedModel, TransferFunctionMatchesNewtonsLawsInEveryMode) {
  // The lumped F_s/w_m^d (the corrected Eq. 13) against the plant written from Newton's laws
  // part by part: the same function of s, so they agree to rounding. Asserted 1e-9 relative from
  // 0.01 Hz to the 500 Hz Nyquist frequency: the lumped polynomials' coefficients span 1e4 ..
  // 1e15, and evaluating them loses ~6 of the 16 digits.
  Rig rig;
  for (OperationMode mode : kAllOperationModes) {
    const AnkleImpedance& h = rig.patient().mode(mode);
    const TransferFunction g =
        srpar_force_per_velocity_command(srpar_lumped_model(rig.platform(), h));
    const StateSpace ss = srpar_from_newton(rig.platform(), h);
    double worst = 0.0;
    for (double f = 0.01; f <= 500.0; f *= 1.2) {
      const double w = 2.0 * kPi * f;
      const std::complex<double> ref = continuous_response(ss, w);
      worst = std::max(worst, std::abs(g.eval({0.0, w}) - ref) / std::abs(ref));
    }
    std::printf("[ measured ] %s mode: lumped F_s/w_d vs Newton's laws, worst %.3g\n",
                std::string(mode_name(mode)).c_str(), worst);
    EXPECT_LT(worst, 1e-9) << mode_name(mode);
  }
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

TEST_P(SrparFrequencyResponse, MatchesTheIndependentModelToTheReadmeFigure) {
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
  const StateSpace newton = srpar_from_newton(rig.platform(), rig.patient().mode(mode));
  double worst = 0.0, worst_f = 0.0, worst_lumped = 0.0, worst_newton = 0.0;
  for (double f : freqs) {
    const double w = 2.0 * kPi * f;
    // Two references: the lumped transfer function sampled through the aliasing sum (what the
    // README's figure is about), and the plant from Newton's laws (above), sampled the same way,
    // which shares nothing with the lumped model.
    const std::complex<double> expected = g.sampled_zoh_response(w, ts, 4000);
    const std::complex<double> newton_ref = sampled_response(newton, w, ts, 4000);
    worst_lumped = std::max(worst_lumped, std::abs(expected - newton_ref) / std::abs(newton_ref));
    // ~20 N of force, but at most 0.2 rad/s of command change per sample: the EPOS PI's
    // K_p = 30.42 A/(rad/s) turns a larger step into a current beyond i_max at once.
    const double amplitude = std::min(20.0 / std::abs(expected), 0.2 / (w * ts));
    bool saturated = false;
    const std::complex<double> measured =
        measure_force_response(plant, f, amplitude, settle, 10000, saturated);
    ASSERT_FALSE(saturated) << "the test must stay in the linear regime at " << f << " Hz";
    const double err = std::abs(measured - expected) / std::abs(expected);
    const double err_newton = std::abs(measured - newton_ref) / std::abs(newton_ref);
    worst_newton = std::max(worst_newton, err_newton);
    EXPECT_LT(err_newton, 2e-11) << mode_name(mode) << " at " << f << " Hz vs Newton's laws";
    // The README's figure (errata, Eq. 13: "matches it, sampled, to 1e-11"; worst measured
    // 8.8e-12, resistive at 0.1 Hz): the simulator integrates the same linear system exactly,
    // so only rounding separates them (settling 25 instead of 15 time constants changes the
    // worst case by 1 %: it is not transient leakage). Asserted 2e-11, twice the figure, for
    // the rounding of other compilers and the sanitizer build.
    EXPECT_LT(err, 2e-11) << mode_name(mode) << " at " << f << " Hz: |G| expected "
                          << std::abs(expected) << ", measured " << std::abs(measured);
    if (err > worst) {
      worst = err;
      worst_f = f;
    }
  }
  std::printf(
      "[ measured ] %s mode: worst complex FRF error %.3g at %.1f Hz (settle %.2f s); "
      "vs Newton's laws %.3g; lumped vs Newton sampled %.3g\n",
      std::string(mode_name(mode)).c_str(), worst, worst_f, settle, worst_newton, worst_lumped);
  // The lumped model sampled against Newton's laws sampled, both by the same sum: rounding.
  EXPECT_LT(worst_lumped, 1e-11);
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
