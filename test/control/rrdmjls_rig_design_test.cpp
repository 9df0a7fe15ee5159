// The rig design of the SRPAR force law: its models against independent derivations, the
// Kalman filter against the scalar closed form, and the design's sensitivity to its weights
// (the paper's rows were pinned by Eq. 45; these must not be).
#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>
#include <complex>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "seactl/config/patient.h"
#include "seactl/config/rrdmjls_design_config.h"
#include "seactl/config/rrdmjls_gain_table_file.h"
#include "seactl/config/rrdmjls_rig_rows.h"
#include "seactl/config/srpar_platform.h"
#include "seactl/control/drive_lag_compensator.h"
#include "seactl/control/mjls_stability.h"
#include "seactl/control/rrdmjls_rig_force_controller.h"
#include "seactl/control/rrdmjls_rig_loop_analysis.h"
#include "seactl/control/steady_state_kalman.h"
#include "seactl/model/linear_discretization.h"
#include "seactl/model/srpar_rig_design_model.h"

namespace seactl {
namespace {

const std::string kDir = std::string(SEACTL_CONFIG_DIR) + "/srpar/";

struct Fixture {
  SrparPlatform platform = config::load_srpar_platform(kDir + "platform.yaml");
  Patient patient =
      config::load_patient(kDir + "patients/table1_subject.yaml", platform.sample_time).patient;
};

TEST(SteadyStateKalman, ScalarRandomWalkMatchesTheClosedForm) {
  // x' = x + w, y = x + v: the prior variance solves P = P + q - P^2/(P + r), i.e.
  // P^2 - q P - q r = 0, P = (q + sqrt(q^2 + 4 q r)) / 2, and L = P / (P + r).
  const double q = 0.3, r = 2.0;
  const SteadyStateKalman k =
      steady_state_kalman(Eigen::MatrixXd::Ones(1, 1), Eigen::MatrixXd::Ones(1, 1),
                          Eigen::MatrixXd::Constant(1, 1, q), Eigen::MatrixXd::Constant(1, 1, r));
  ASSERT_TRUE(k.converged);
  const double p = 0.5 * (q + std::sqrt(q * q + 4.0 * q * r));
  EXPECT_NEAR(k.p(0, 0), p, 1e-10 * p);
  EXPECT_NEAR(k.l(0, 0), p / (p + r), 1e-10);
}

TEST(SteadyStateKalman, SrparFilterSolvesItsRiccatiEquationAndIsStable) {
  Fixture f;
  for (OperationMode m : kAllOperationModes) {
    const SrparRigEstimatorModel e = srpar_rig_estimator_model(f.platform, f.patient.mode(m));
    Eigen::Matrix4d w = Eigen::Matrix4d::Zero();
    w(3, 3) = 0.03 * 0.03;
    w += e.b * e.b.transpose();
    const Eigen::Matrix2d v = Eigen::Vector2d(0.49 * 0.49, 0.00091 * 0.00091).asDiagonal();
    const SteadyStateKalman k = steady_state_kalman(e.a, e.c, w, v);
    ASSERT_TRUE(k.converged) << mode_name(m);
    const Eigen::MatrixXd& p = k.p;
    const Eigen::MatrixXd s = e.c * p * e.c.transpose() + v;
    const Eigen::MatrixXd residual =
        e.a * p * e.a.transpose() + w -
        e.a * p * e.c.transpose() * s.inverse() * e.c * p * e.a.transpose() - p;
    EXPECT_LT(residual.norm(), 1e-9 * p.norm()) << mode_name(m);
    const Eigen::Matrix4d err = (Eigen::Matrix4d::Identity() - k.l * e.c) * e.a;
    EXPECT_LT(err.eigenvalues().cwiseAbs().maxCoeff(), 1.0) << mode_name(m);
  }
}

TEST(SrparRigModel, LoadPolesAreTheContinuousOnesSampled) {
  // The regulator model's load block [s_l, F_s] with d = 0 has the characteristic polynomial
  // J_l s^2 + C_l s + K_s J^2 (the load on the spring, its own stiffness lumped into d); ZOH
  // maps its roots to e^{s T_s}.
  Fixture f;
  for (OperationMode m : kAllOperationModes) {
    const AnkleImpedance& ankle = f.patient.mode(m);
    const SrparRigRegulatorModel reg = srpar_rig_regulator_model(f.platform, ankle, {0});
    const double jl = f.platform.platform_inertia + ankle.inertia;
    const double cl = f.platform.platform_damping + ankle.damping;
    const double k = f.platform.spring_stiffness * f.platform.jacobian * f.platform.jacobian;
    const std::complex<double> disc = std::sqrt(std::complex<double>(cl * cl - 4.0 * jl * k));
    const double ts = f.platform.sample_time;
    std::array<std::complex<double>, 2> expected = {std::exp((-cl + disc) / (2.0 * jl) * ts),
                                                    std::exp((-cl - disc) / (2.0 * jl) * ts)};
    const Eigen::VectorXcd got = reg.f.topLeftCorner(2, 2).eigenvalues();
    for (const auto& z : expected) {
      const double best = std::min(std::abs(got(0) - z), std::abs(got(1) - z));
      EXPECT_LT(best, 1e-12) << mode_name(m);
    }
  }
}

TEST(SrparRigModel, SteadyMotorVelocityDrivesTheLoadThroughItsDamping) {
  // A constant motor velocity w with the patient's stiffness lumped away: the load moves at
  // w_l = w / (rho N_p J) and the spring carries its damping force, F_s = C_l w_l / J.
  Fixture f;
  const AnkleImpedance& ankle = f.patient.mode(OperationMode::kResistive);
  const SrparRigRegulatorModel reg = srpar_rig_regulator_model(f.platform, ankle, {2});
  Eigen::VectorXd x = Eigen::VectorXd::Zero(reg.f.rows());
  const double w = 3.0;
  for (int k = 0; k < 20000; ++k) x = reg.f * x + reg.b * w;
  const double cl = f.platform.platform_damping + ankle.damping;
  const double expected =
      cl * w / (f.platform.motor_to_nut() * f.platform.jacobian * f.platform.jacobian);
  EXPECT_NEAR(x(1), expected, 1e-9 * expected);
  // s_l = -K_s J w_l = -a w: the load's motion cancels the motor's, dF_s = s_l + a w = 0.
  const double a = f.platform.spring_stiffness / f.platform.motor_to_nut();
  EXPECT_NEAR(x(0), -a * w, 1e-9 * a * w);
}

TEST(SrparRigModel, DelayedCommandReachesTheForceExactlyDSamplesLater) {
  Fixture f;
  const AnkleImpedance& ankle = f.patient.mode(OperationMode::kPassive);
  for (int d : {1, 3}) {
    const SrparRigRegulatorModel reg = srpar_rig_regulator_model(f.platform, ankle, {d});
    Eigen::VectorXd x = Eigen::VectorXd::Zero(reg.f.rows());
    x = reg.f * x + reg.b * 1.0;  // one pulse, then nothing
    for (int k = 1; k < d; ++k) {
      x = reg.f * x;
      EXPECT_EQ(x(1), 0.0) << "D " << d << " k " << k;
    }
    x = reg.f * x;
    EXPECT_GT(x(1), 0.0) << "D " << d;
  }
}

TEST(SrparRigModel, UncertaintyOfALinearParameterIsExact) {
  // B is linear in the drive gain, so H E_B of its block is exactly B(1 + r) - B.
  Fixture f;
  const AnkleImpedance& ankle = f.patient.mode(OperationMode::kResistive);
  SrparRigParameterRanges r;
  r.drive_gain = 0.2;
  const SrparRigUncertainty u = srpar_rig_uncertainty(f.platform, ankle, {3}, r);
  SrparRigParameterScale hi;
  hi.drive_gain = 1.2;
  const SrparRigRegulatorModel nominal = srpar_rig_regulator_model(f.platform, ankle, {3});
  const SrparRigRegulatorModel up = srpar_rig_regulator_model(f.platform, ankle, {3}, hi);
  const Eigen::MatrixXd db = u.h * u.e_b;
  const Eigen::MatrixXd df = u.h * u.e_f;
  EXPECT_LT((db - (up.b - nominal.b)).norm(), 1e-12);
  EXPECT_LT((df - (up.f_closed - nominal.f_closed)).norm(), 1e-12);
}

TEST(RrDmjlsRigDesign, ShippedDesignIsMeanSquareStableWithOneMoreSampleOfDelay) {
  const config::RrDmjlsDesign d = config::load_rrdmjls_design(kDir + "design_rrdmjls_rig.yaml");
  ASSERT_EQ(d.plant, config::RrDmjlsDesign::Plant::kSrparRig);
  const RrDmjlsSolution sol = solve_rrdmjls(d.problem);
  ASSERT_TRUE(sol.converged);
  const MjlsStabilityReport st = closed_loop_mean_square_stability(d.problem, sol.k);
  EXPECT_LT(st.reduced_radius, 1.0);
  // The same rows on the model with D + 1 (two samples of CANopen delay instead of one).
  Fixture f;
  std::vector<Eigen::MatrixXd> fs, bs, ks;
  for (std::size_t i = 0; i < 3; ++i) {
    const SrparRigRegulatorModel m =
        srpar_rig_regulator_model(f.platform, f.patient.modes[i], {d.rig.delay() + 1});
    fs.push_back(m.f);
    bs.push_back(m.b);
    Eigen::MatrixXd row = Eigen::MatrixXd::Zero(1, m.f.cols());
    row.leftCols(sol.k[i].cols()) = sol.k[i] + d.rig.u_s[i];
    ks.push_back(row);
  }
  const double delayed =
      closed_loop_mean_square_stability(fs, bs, ks, d.problem.transition).reduced_radius;
  EXPECT_LT(delayed, 1.0);
  std::printf("[ measured ] MS radius %.6f as designed (D = %d), %.6f with D = %d\n",
              st.reduced_radius, d.rig.delay(), delayed, d.rig.delay() + 1);
}

TEST(RrDmjlsRigDesign, TheWeightsShapeTheGains) {
  // Eq. 45 pinned the paper's rows to -E_F / E_B whatever Q and R were. With rows from the
  // parameter ranges, a tenfold integral weight must change the integral gain markedly and in
  // the right direction.
  config::RrDmjlsDesign d = config::load_rrdmjls_design(kDir + "design_rrdmjls_rig.yaml");
  const RrDmjlsSolution base = solve_rrdmjls(d.problem);
  for (RrDmjlsMode& m : d.problem.modes) m.q(2, 2) *= 10.0;
  const RrDmjlsSolution hot = solve_rrdmjls(d.problem);
  ASSERT_TRUE(base.converged && hot.converged);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_GT(hot.k[i](0, 2), 1.5 * base.k[i](0, 2)) << d.mode_names[i];
  }
}

RrDmjlsRigRows test_rows() {
  RrDmjlsRigRows rows;
  rows.delay = 1;
  rows.velocity_source_gain = 63.66;
  for (auto& m : rows.modes) {
    m.k = {0.0, -1.0, 10.0, -0.05};
    m.a.setIdentity();
    m.c << 0, 1, 0, 0, 0, 0, 1, 0;
    m.l.setZero();  // the estimate stays at its start: the law sees what the test says
  }
  rows.modes[2].k = {0.0, -2.0, 20.0, -0.1};
  return rows;
}

TEST(RrDmjlsRigForceController, ModeChangeIsBumpless) {
  RrDmjlsRigForceController c({test_rows(), 0.001, 500.0, 25.0, 0.9});
  const SrparRigMeasurement y{10.0, 0.0, 0.0};
  double u = 0.0;
  for (int k = 0; k < 200; ++k) u = c.step(20.0, 0.0, y, OperationMode::kResistive);
  const double after = c.step(20.0, 0.0, y, OperationMode::kPassive);
  // Without the transfer the passive row's doubled gains would jump the command by ~|u|.
  EXPECT_NEAR(after, u, 0.05 * std::abs(u) + 0.05);
  EXPECT_EQ(c.active_mode(), OperationMode::kPassive);
}

TEST(RrDmjlsRigForceController, IntegralHoldsWhileTheDriveIsAtItsCurrentLimit) {
  RrDmjlsRigForceController c({test_rows(), 0.001, 500.0, 25.0, 0.9});
  const SrparRigMeasurement free{10.0, 0.0, 5.0}, limited{10.0, 0.0, 24.0};
  c.step(20.0, 0.0, free, OperationMode::kResistive);
  const double x0 = c.integral_state();
  c.step(20.0, 0.0, limited, OperationMode::kResistive);  // 24 A >= 0.9 * 25 A
  EXPECT_TRUE(c.integral_held());
  EXPECT_EQ(c.integral_state(), x0);
  c.step(20.0, 0.0, free, OperationMode::kResistive);
  EXPECT_FALSE(c.integral_held());
  EXPECT_GT(c.integral_state(), x0);  // F_d > F_s integrates up again
}

TEST(RrDmjlsRigForceController, ReferenceRateFeedsForwardThroughTheVelocitySourceGain) {
  RrDmjlsRigForceController c({test_rows(), 0.001, 500.0, 25.0, 0.9});
  const SrparRigMeasurement y{0.0, 0.0, 0.0};
  const double u0 = c.step(0.0, 0.0, y, OperationMode::kFixed);
  c.reset();
  const double u1 = c.step(0.0, 636.6, y, OperationMode::kFixed);
  EXPECT_NEAR(u1 - u0, 10.0, 1e-9);  // dF_d/dt / a = 636.6 / 63.66
}

}  // namespace
}  // namespace seactl

namespace seactl {
namespace {

/// The shipped table's rows as the runtime loads them.
RrDmjlsRigRows shipped_rows() {
  const config::RrDmjlsDesign d = config::load_rrdmjls_design(kDir + "design_rrdmjls_rig.yaml");
  return config::load_rrdmjls_gain_table(kDir + "gains_rrdmjls_rig.yaml",
                                         config::hash_string(d.inputs_hash))
      .rig;
}

/// The runtime force law on the linear plant of the analysis, simulated sample by sample.
struct LinearLoop {
  Eigen::Matrix3d ad;
  Eigen::Vector3d bd;
  double rn, ks, jac;
  int delay;
  LinearLoop(const SrparPlatform& p, const AnkleImpedance& ankle, int d)
      : rn(p.motor_to_nut()), ks(p.spring_stiffness), jac(p.jacobian), delay(d) {
    const double jl = p.platform_inertia + ankle.inertia;
    const double cl = p.platform_damping + ankle.damping;
    Eigen::Matrix3d ac;
    ac << -cl / jl, -ks * jac * jac / jl, ks * jac * ankle.stiffness / jl, 1, 0, 0,
        -1.0 / (ks * jac), 0, 0;
    const DiscreteLinearSystem z =
        zoh_discretize(ac, Eigen::Vector3d(0, ks / rn, 0), p.sample_time);
    ad = z.ad;
    bd = z.bd;
  }
};

/// F_s / F_d of the runtime law on the analysis's linear plant at `fr` Hz, demodulated over 2 s
/// after a 2 s transient (no noise; for any mode).
/// F_s / F_d of the runtime law at `fr` Hz on a discrete plant x' = A x + B u_{k-D} (its states
/// [s_l, F_s, phi_l, ...]), demodulated over 2 s after a 2 s transient (no noise).
std::complex<double> simulated_gain_on(const Eigen::MatrixXd& ad, const Eigen::VectorXd& bd,
                                       const SrparPlatform& p, const RrDmjlsRigRows& rows,
                                       OperationMode mode, double fr) {
  RrDmjlsRigForceController c({rows, p.sample_time, 1e9, 1e9, 0.9});
  Eigen::VectorXd x = Eigen::VectorXd::Zero(ad.rows());
  std::vector<double> hist(static_cast<std::size_t>(rows.delay) + 1, 0.0);
  const double ts = p.sample_time, rn = p.motor_to_nut(), ks = p.spring_stiffness;
  std::complex<double> num = 0.0, den = 0.0;
  double r_prev = 0.0;
  for (int k = 0; k < 4000; ++k) {
    const double t = k * ts;
    const double r = 10.0 * std::sin(2.0 * std::numbers::pi * fr * t);
    const double phim = rn * (x(1) / ks + p.jacobian * x(2));
    const double u = c.step(r, k ? (r - r_prev) / ts : 0.0, {x(1), phim, 0.0}, mode);
    r_prev = r;
    if (k >= 2000) {
      const std::complex<double> e = std::polar(1.0, -2.0 * std::numbers::pi * fr * t);
      num += x(1) * e;
      den += r * e;
    }
    for (std::size_t j = hist.size() - 1; j > 0; --j) hist[j] = hist[j - 1];
    hist[0] = u;
    x = ad * x + bd * hist[static_cast<std::size_t>(rows.delay)];
  }
  return num / den;
}

/// The same on the analysis's linear plant (for any mode).
std::complex<double> simulated_gain(const Fixture& f, const RrDmjlsRigRows& rows,
                                    OperationMode mode, double fr) {
  const LinearLoop plant(f.platform, f.patient.mode(mode), rows.delay);
  return simulated_gain_on(plant.ad, plant.bd, f.platform, rows, mode, fr);
}

TEST(RigLoopAnalysis, PredictsWhatTheRuntimeLawDoesOnTheSamePlant) {
  Fixture f;
  const RrDmjlsRigRows rows = shipped_rows();
  const OperationMode mode = OperationMode::kPassive;
  const LinearLoop plant(f.platform, f.patient.mode(mode), rows.delay);
  const double sf = 0.5, sp = 0.001;
  const Eigen::Matrix2d v = Eigen::Vector2d(sf * sf, sp * sp).asDiagonal();
  const RigLoopPrediction pr =
      predict_rig_loop(f.platform, f.patient.mode(mode), rows, mode, v, rows.delay, 5.0);
  ASSERT_LT(pr.spectral_radius, 1.0);
  // Noise: 200,000 samples of Gaussian measurement noise, F_d = 0.
  RrDmjlsRigForceController c({rows, f.platform.sample_time, 1e9, 1e9, 0.9});
  std::mt19937_64 rng(7);
  std::normal_distribution<double> nf(0.0, sf), np(0.0, sp);
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  std::vector<double> hist(static_cast<std::size_t>(plant.delay) + 1, 0.0);
  double sum = 0.0, prev = 0.0;
  const int n = 200000, skip = 2000;
  for (int k = 0; k < n + skip; ++k) {
    const double phim = plant.rn * (x(1) / plant.ks + plant.jac * x(2));
    const double u = c.step(0.0, 0.0, {x(1) + nf(rng), phim + np(rng), 0.0}, mode);
    for (std::size_t j = hist.size() - 1; j > 0; --j) hist[j] = hist[j - 1];
    hist[0] = u;
    x = plant.ad * x + plant.bd * hist[static_cast<std::size_t>(plant.delay)];
    if (k >= skip) sum += (u - prev) * (u - prev);
    prev = u;
  }
  const double sim_rms = std::sqrt(sum / n);
  std::printf("[ measured ] command change rms: predicted %.4f, simulated %.4f rad/s\n",
              pr.command_change_rms, sim_rms);
  // 200,000 samples of a correlated process: a few per cent of sampling error at most.
  EXPECT_NEAR(sim_rms, pr.command_change_rms, 0.03 * pr.command_change_rms);
  // Gain: a 5 Hz, 10 N sine, no noise, measured after the transient.
  const std::complex<double> sim_gain = simulated_gain(f, rows, mode, 5.0);
  std::printf(
      "[ measured ] F_s/F_d at 5 Hz: predicted %.4f at %.2f deg, simulated %.4f at %.2f deg\n",
      std::abs(pr.probe_gain), std::arg(pr.probe_gain) * 180.0 / std::numbers::pi,
      std::abs(sim_gain), std::arg(sim_gain) * 180.0 / std::numbers::pi);
  // 2 s of steady sine after a 2 s transient of a loop with a radius well inside 1: the
  // demodulated gain is the linear one to well under 1 %.
  EXPECT_LT(std::abs(sim_gain - pr.probe_gain), 0.01 * std::abs(pr.probe_gain));
}

// Issue 24 (tolerances far looser than the code achieves; one mode of three): the prediction
// against the runtime law in every mode, at 2, 5 and 20 Hz, to the agreement the correct code
// reaches. A whole-sample error in the delayed-command states of the analysis passed the 1 %
// above. Measured: a relative difference of 4.0e-8 at worst (passive, 2 Hz: the slowest
// transient left after 2 s), 9e-9 and 6e-10 at 5 and 20 Hz, 3e-11 to 2e-15 in the fixed and
// resistive modes. Hence 1e-6: 25 times the worst residual, four orders below the 1 % above.
TEST(RigLoopAnalysis, PredictsTheRuntimeLawsGainInEveryModeToTheDigitsItAchieves) {
  Fixture f;
  const RrDmjlsRigRows rows = shipped_rows();
  const Eigen::Matrix2d v = Eigen::Vector2d(0.25, 1e-6).asDiagonal();
  double worst = 0.0;
  for (const OperationMode mode : kAllOperationModes) {
    for (const double fr : {2.0, 5.0, 20.0}) {
      const RigLoopPrediction pr =
          predict_rig_loop(f.platform, f.patient.mode(mode), rows, mode, v, rows.delay, fr);
      ASSERT_LT(pr.spectral_radius, 1.0);
      const std::complex<double> sim = simulated_gain(f, rows, mode, fr);
      const double rel = std::abs(sim - pr.probe_gain) / std::abs(pr.probe_gain);
      worst = std::max(worst, rel);
      std::printf(
          "[ measured ] %s %4.1f Hz: F_s/F_d predicted %.6f at %.3f deg, simulated %.6f at "
          "%.3f deg, relative difference %.2e\n",
          std::string(mode_name(mode)).c_str(), fr, std::abs(pr.probe_gain),
          std::arg(pr.probe_gain) * 180.0 / std::numbers::pi, std::abs(sim),
          std::arg(sim) * 180.0 / std::numbers::pi, rel);
      EXPECT_LT(rel, 1e-6) << mode_name(mode) << " at " << fr << " Hz";
    }
  }
  std::printf("[ measured ] worst relative difference %.2e\n", worst);
}

}  // namespace
}  // namespace seactl

namespace seactl {
namespace {

/// An identification of a drive with a lag (f_n 60 Hz, zeta 1.2: a slow velocity loop), 1
/// sample of transport: its lines are the model's own.
config::SrparIdentificationFile lag_identification(const SrparPlatform& p) {
  config::SrparIdentificationFile id;
  id.file = "synthetic.yaml";
  id.content_hash = "fnv1a64:0000000000000001";
  id.sample_time = p.sample_time;
  id.drive = {1.0, 1.6e-3, 60.0, 1.2};
  id.drive_gain = {1.0, 0.005};
  id.equivalent_delay = {id.drive.equivalent_delay(), 1e-5};
  id.transport_samples = 1;
  id.drive_delay_samples = config::drive_delay_split(id.equivalent_delay.value / p.sample_time, 1);
  id.spring_stiffness = {p.spring_stiffness, 0.01 * p.spring_stiffness};
  id.force_noise = 0.4;
  for (double f = 1.0; f < 200.0; f *= 1.2) id.velocity_lines.push_back({f, id.drive.response(f)});
  return id;
}

/// The rows `design rrdmjls` writes for a design (its Kalman filters and whole rows).
RrDmjlsRigRows designed_rows(const config::RrDmjlsDesign& d) {
  const RrDmjlsSolution sol = solve_rrdmjls(d.problem);
  EXPECT_TRUE(sol.converged);
  bool converged = false;
  const std::vector<Eigen::MatrixXd> kalman = config::rig_kalman_gains(d, converged);
  EXPECT_TRUE(converged);
  return config::rig_rows(d, sol, kalman);
}

/// The shipped rig design file without its drive_compensation (its files by absolute path),
/// written to a temporary file: a lag designed for as measured.
std::filesystem::path design_without_compensation() {
  std::ifstream in(kDir + "design_rrdmjls_rig.yaml");
  std::string t((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t a = t.find("drive_compensation:"), b = t.find("parameter_ranges:");
  EXPECT_LT(a, b);
  t.erase(a, b - a);
  t.replace(t.find("platform: platform.yaml"), 23, "platform: " + kDir + "platform.yaml");
  t.replace(t.find("patient: patients/"), 18, "patient: " + kDir + "patients/");
  const std::filesystem::path p =
      std::filesystem::temp_directory_path() /
      ("seactl_design_no_compensation_" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(p) << t;
  return p;
}

/// The runtime law on a plant with the identification's lag (60 Hz, zeta 1.2) after its delay,
/// written here from the continuous model (load and lag, ZOH together), against the analysis
/// of design `d`: the worst relative difference of F_s / F_d over the modes at 2, 5, 20 Hz.
double lag_plant_against_prediction(const Fixture& f, const config::RrDmjlsDesign& d,
                                    const char* what) {
  const RrDmjlsRigRows rows = designed_rows(d);
  EXPECT_EQ(rows.drive_states, 2);
  const Eigen::Matrix2d v = Eigen::Vector2d(0.25, 1e-6).asDiagonal();
  const double ts = f.platform.sample_time, rn = f.platform.motor_to_nut();
  const double ks = f.platform.spring_stiffness, jac = f.platform.jacobian;
  const double wn = 2.0 * std::numbers::pi * 60.0;
  double worst = 0.0;
  for (const OperationMode mode : kAllOperationModes) {
    const AnkleImpedance& ankle = f.patient.mode(mode);
    const double jl = f.platform.platform_inertia + ankle.inertia;
    const double cl = f.platform.platform_damping + ankle.damping;
    Eigen::MatrixXd ac(5, 5);
    ac << -cl / jl, -ks * jac * jac / jl, ks * jac * ankle.stiffness / jl, 0, 0,  //
        1, 0, 0, ks / rn, 0,                                                      //
        -1.0 / (ks * jac), 0, 0, 0, 0,                                            //
        0, 0, 0, 0, 1,                                                            //
        0, 0, 0, -wn * wn, -2.0 * 1.2 * wn;
    Eigen::VectorXd bc = Eigen::VectorXd::Zero(5);
    bc(4) = wn * wn;
    const DiscreteLinearSystem plant = zoh_discretize(ac, bc, ts);
    for (const double fr : {2.0, 5.0, 20.0}) {
      const RigLoopPrediction pr =
          predict_rig_loop(f.platform, ankle, rows, mode, v, rows.delay, fr, d.rig.drive);
      EXPECT_LT(pr.spectral_radius, 1.0);
      const std::complex<double> sim =
          simulated_gain_on(plant.ad, plant.bd, f.platform, rows, mode, fr);
      const double rel = std::abs(sim - pr.probe_gain) / std::abs(pr.probe_gain);
      worst = std::max(worst, rel);
      std::printf(
          "[ measured ] %s, %s %4.1f Hz: predicted %.6f at %.3f deg, simulated %.6f at %.3f "
          "deg, relative difference %.2e\n",
          what, std::string(mode_name(mode)).c_str(), fr, std::abs(pr.probe_gain),
          std::arg(pr.probe_gain) * 180.0 / std::numbers::pi, std::abs(sim),
          std::arg(sim) * 180.0 / std::numbers::pi, rel);
    }
  }
  std::printf("[ measured ] %s: worst relative difference %.2e\n", what, worst);
  return worst;
}

TEST(RigLoopAnalysis, WithTheDrivesLagPredictsWhatTheRuntimeLawDoes) {
  // The design from an identified drive lag, designed for as measured (a design file without
  // drive_compensation): the runtime law (its two simulations of the lag) on a plant that has
  // that lag after its delay, against the analysis. The same agreement as the pure delay
  // reaches (1e-6 above).
  Fixture f;
  const config::SrparIdentificationFile id = lag_identification(f.platform);
  const std::filesystem::path plain = design_without_compensation();
  const config::RrDmjlsDesign d = config::load_rrdmjls_design(plain, nullptr, nullptr, &id);
  std::filesystem::remove(plain);
  ASSERT_TRUE(d.rig.drive.has_value());
  ASSERT_FALSE(d.rig.compensation.has_value());
  EXPECT_EQ(d.rig.drive->natural_frequency, 60.0);
  EXPECT_EQ(d.rig.delay(), 1);  // tau 1.6 ms, held: round(1.6 - 0.5) samples, the transport
  EXPECT_LT(lag_plant_against_prediction(f, d, "lag"), 1e-6);
}

TEST(RigLoopAnalysis, ACompensatedLagIsTheTargetsAtTheSamples) {
  // The same lag with the shipped design file: 2 zeta / w_n is 6.4 ms against the target's 1.9,
  // so it is compensated to the target (115.5 Hz, zeta 0.70) and the design is for the target.
  // The runtime law through its compensator on the plant with the measured lag, against the
  // analysis of the target: the compensator makes the drive's velocity the target's at every
  // sample, but the spring integrates the velocity between the samples too, where the two lags
  // differ. Measured: 1.1e-6 at 2 Hz to 9.6e-5 at 20 Hz (against 3e-9 at worst for the lag
  // designed as measured); the tolerance is twice the worst.
  Fixture f;
  const config::SrparIdentificationFile id = lag_identification(f.platform);
  const config::RrDmjlsDesign d =
      config::load_rrdmjls_design(kDir + "design_rrdmjls_rig.yaml", nullptr, nullptr, &id);
  ASSERT_TRUE(d.rig.compensation.has_value());
  ASSERT_TRUE(d.rig.drive.has_value());
  EXPECT_EQ(d.rig.drive->natural_frequency, 115.5);
  EXPECT_EQ(d.rig.compensation->measured.natural_frequency, 60.0);
  EXPECT_LT(lag_plant_against_prediction(f, d, "compensated lag"), 2e-4);
}

TEST(SrparRigDesignModel, AFastDriveLagIsThePureDelay) {
  // The lag's model at f_n = 20 kHz (a drive 20 times faster than the sampling): from the
  // command to the spring force, the regulator's model with the lag is the pure-delay one
  // delayed by the lag's own 2 zeta / w_n = 11 us. That is a fraction of a sample, which the
  // discrete model holds only to second order in w T_s: the tolerance on the magnitude is
  // 1e-3 plus (w T_s)^2 times the fraction (0.4 % at 100 Hz; measured: 0.2 %), on the phase
  // the lag's own plus 1e-4 rad.
  Fixture f;
  const AnkleImpedance& ankle = f.patient.mode(OperationMode::kResistive);
  const SrparRigRegulatorModel pure = srpar_rig_regulator_model(f.platform, ankle, {3});
  const SrparRigRegulatorModel lag =
      srpar_rig_regulator_model(f.platform, ankle, {3, SrparDriveLag{20000.0, 0.7}});
  ASSERT_EQ(lag.f.rows(), pure.f.rows() + 2);
  const auto response = [](const SrparRigRegulatorModel& m, double fr) {
    const Eigen::Index n = m.f.rows();
    const std::complex<double> z = std::polar(1.0, 2.0 * std::numbers::pi * fr * 1e-3);
    const Eigen::VectorXcd x =
        (z * Eigen::MatrixXcd::Identity(n, n) - m.f.cast<std::complex<double>>())
            .partialPivLu()
            .solve(m.b.cast<std::complex<double>>());
    return x(1);  // e_F: the spring force's part
  };
  const double lag_s = 2.0 * 0.7 / (2.0 * std::numbers::pi * 20000.0);
  for (const double fr : {1.0, 10.0, 100.0}) {
    const std::complex<double> a = response(pure, fr), b = response(lag, fr);
    const double w = 2.0 * std::numbers::pi * fr, wt = w * 1e-3;
    std::printf("[ measured ] %5.1f Hz: pure delay %.6f at %.3f deg, 20 kHz lag %.6f at %.3f deg\n",
                fr, std::abs(a), std::arg(a) * 180.0 / std::numbers::pi, std::abs(b),
                std::arg(b) * 180.0 / std::numbers::pi);
    EXPECT_NEAR(std::abs(b), std::abs(a), (1e-3 + wt * wt * lag_s / 1e-3) * std::abs(a)) << fr;
    EXPECT_NEAR(std::arg(b / a), 0.0, w * lag_s + 1e-4) << fr;
  }
}

TEST(RrDmjlsRigRows, TheLagsDelayIsTwoZetaOverOmega) {
  // What the force law adds to a profile's preview for a design on the drive's lag: the
  // discrete lag's low-frequency delay, a sample's mean against u_{k-D}, is the continuous
  // lag's 2 zeta / w_n (the lags the identification fitted on the shipped drive and on the
  // velocity loops x0.3 and x3). The exact ZOH matches it to the discretization's rounding:
  // 1e-3 sample. Without a lag: 0.
  Fixture f;
  const AnkleImpedance& ankle = f.patient.mode(OperationMode::kFixed);
  for (const SrparDriveLag lag :
       {SrparDriveLag{115.5, 0.70}, SrparDriveLag{68.8, 1.78}, SrparDriveLag{162.7, 0.13}}) {
    const SrparRigEstimatorModel m = srpar_rig_estimator_model(f.platform, ankle, lag);
    RrDmjlsRigRows rows;
    rows.delay = 1;
    rows.drive_states = 2;
    rows.drive_a = m.drive_a;
    rows.drive_b = m.drive_b;
    const double expected =
        2.0 * lag.damping / (2.0 * std::numbers::pi * lag.natural_frequency) / 1e-3;
    std::printf("[ measured ] lag %.1f Hz, zeta %.2f: %.4f samples (2 zeta / w_n: %.4f)\n",
                lag.natural_frequency, lag.damping, rows.lag_delay_samples(), expected);
    EXPECT_NEAR(rows.lag_delay_samples(), expected, 1e-3) << lag.natural_frequency;
  }
  EXPECT_EQ(RrDmjlsRigRows{}.lag_delay_samples(), 0.0);
}

TEST(RrDmjlsRigForceController, ACompensatedDriveGetsTheCommandThroughTheCompensator) {
  // The same rows with and without a drive compensation, fed the same measurements: the
  // regulator, its filter and its command history run on the command before the compensator
  // (the one the design's drive answers to), so the uncompensated law's command is exactly that
  // command, and the compensated law sends it through DriveLagCompensator.
  RrDmjlsRigRows plain = shipped_rows();
  RrDmjlsRigRows comp = plain;
  const DriveCompensation dc{{0.960199, 68.8083, 1.77479}, {1.0, 115.5, 0.70}};
  comp.compensation = dc;
  RrDmjlsRigForceController a({plain, 0.001, 500.0, 25.0, 0.9});
  RrDmjlsRigForceController b({comp, 0.001, 500.0, 25.0, 0.9});
  DriveLagCompensator reference(dc.measured, dc.target, 0.001);
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.5);
  double worst = 0.0, largest_share = 0.0;
  for (int k = 0; k < 2000; ++k) {
    const double t = k * 0.001;
    const double f_d = 40.0 * std::sin(2.0 * std::numbers::pi * 3.0 * t);
    const double rate =
        40.0 * 2.0 * std::numbers::pi * 3.0 * std::cos(2.0 * std::numbers::pi * 3.0 * t);
    const SrparRigMeasurement y{f_d + noise(rng), 0.01 * std::sin(7.0 * t), 0.0};
    const OperationMode mode = k < 1000 ? OperationMode::kResistive : OperationMode::kPassive;
    const double u = a.step(f_d, rate, y, mode);
    const double sent = b.step(f_d, rate, y, mode);
    EXPECT_FALSE(b.output_limited());
    worst = std::max(worst, std::abs(sent - reference.step(u)));
    EXPECT_NEAR(b.compensation(), sent - u, 1e-12);
    largest_share = std::max(largest_share, std::abs(b.compensation()));
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_GT(largest_share, 1.0);  // the compensator did act: the test can fail
  // reset(): the compensator starts from rest again, as the law does.
  a.reset();
  b.reset();
  reference.reset(0.0);
  const double u = a.step(5.0, 0.0, {0.0, 0.0, 0.0}, OperationMode::kFixed);
  EXPECT_NEAR(b.step(5.0, 0.0, {0.0, 0.0, 0.0}, OperationMode::kFixed), reference.step(u), 1e-12);
}

}  // namespace
}  // namespace seactl
