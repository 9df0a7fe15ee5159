// The frequency-response estimator against systems whose response is known in closed form, and
// the chirp experiments end to end on the simulated SRPAR.
#include "seactl/experiments/frequency_response.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>
#include <random>

#include "seactl/experiments/chirp_experiments.h"
#include "seactl/experiments/nyquist_curves.h"

namespace seactl::experiments {
namespace {

using C = std::complex<double>;
constexpr double kTs = 1e-3;
constexpr double kPi = std::numbers::pi;

/// The force chirp of the experiment: 0-8 Hz over 32 s, 3 s at rest, at 1 kHz.
std::vector<double> chirp_record(double amplitude = 100.0) {
  ChirpOptions o;
  o.amplitude = amplitude;
  SignalProfile s;
  s.type = SignalProfile::Type::kChirp;
  s.amplitude = o.amplitude;
  s.f_end = o.f_end;
  s.sweep_time = o.sweep();
  s.end_after_sweep = true;
  const auto n = static_cast<std::size_t>(std::llround((o.sweep() + o.rest) / kTs));
  std::vector<double> u(n);
  for (std::size_t i = 0; i < n; ++i) u[i] = s.value_at(static_cast<double>(i) * kTs);
  return u;
}

/// y[n] = a y[n-1] + (1 - a) u[n]: H(z) = (1 - a) / (1 - a z^-1).
std::vector<double> first_order(const std::vector<double>& u, double a) {
  std::vector<double> y(u.size());
  double prev = 0.0;
  for (std::size_t i = 0; i < u.size(); ++i) y[i] = prev = a * prev + (1.0 - a) * u[i];
  return y;
}
C first_order_h(double a, double f) {
  const C z = std::polar(1.0, 2.0 * kPi * f * kTs);
  return (1.0 - a) / (1.0 - a / z);
}

/// A resonant second-order section y[n] = b0 u[n] - a1 y[n-1] - a2 y[n-2] with unit DC gain:
/// poles at r e^{+-j theta}.
struct Resonator {
  double a1, a2, b0;
  Resonator(double r, double theta)
      : a1(-2.0 * r * std::cos(theta)), a2(r * r), b0(1.0 + a1 + a2) {}
  std::vector<double> run(const std::vector<double>& u) const {
    std::vector<double> y(u.size());
    double y1 = 0.0, y2 = 0.0;
    for (std::size_t i = 0; i < u.size(); ++i) {
      y[i] = b0 * u[i] - a1 * y1 - a2 * y2;
      y2 = y1;
      y1 = y[i];
    }
    return y;
  }
  C h(double f) const {
    const C zi = std::polar(1.0, -2.0 * kPi * f * kTs);
    return b0 / (1.0 + a1 * zi + a2 * zi * zi);
  }
};

double db(C h) { return 20.0 * std::log10(std::abs(h)); }

TEST(FrequencyResponse, FirstOrderFilterExactlyAndItsAnalyticCutoff) {
  // The -3 dB point of the first-order section, analytically: |H|^2 = 1/2 where
  // 1 - 2 a cos w + a^2 = 2 (1 - a)^2, i.e. cos w = (1 + a^2 - 2 (1 - a)^2) / (2 a).
  const double a = std::exp(-2.0 * kPi * 1.5 * kTs);  // a pole at ~1.5 Hz
  const double wc = std::acos((1.0 + a * a - 2.0 * (1.0 - a) * (1.0 - a)) / (2.0 * a));
  const double fc = wc / (2.0 * kPi * kTs);
  const double phase_c = -std::atan2(a * std::sin(wc), 1.0 - a * std::cos(wc)) * 180.0 / kPi;
  const std::vector<double> u = chirp_record();
  const FrequencyResponse h =
      estimate_frequency_response(u, first_order(u, a), kTs, log_frequencies(0.05, 8.0, 200));
  // Chirp and response both inside the record (the output decays as a^n: a^3000 ~ 5e-13 after
  // the 3 s rest), so Y / U is H itself up to rounding: 1e-9 relative leaves a 1000x margin.
  for (std::size_t i = 0; i < h.size(); ++i) {
    const C want = first_order_h(a, h.frequency[i]);
    EXPECT_LT(std::abs(h.response[i] - want) / std::abs(want), 1e-9) << h.frequency[i] << " Hz";
  }
  const ClosedLoopFigures f = closed_loop_figures(h);
  // The grid steps 2.6 % in frequency; the dB curve interpolated linearly in log f over one
  // step near the cut-off (slope ~ -3 dB per octave there, curvature small) is off by far less
  // than a step: 0.5 % of f_c, and 0.5 deg of phase.
  EXPECT_NEAR(f.bandwidth, fc, 0.005 * fc);
  EXPECT_NEAR(f.phase_at_cutoff_deg, phase_c, 0.5);
  EXPECT_NEAR(phase_c, -45.0, 1.0);  // sanity of the analytic value: first order, -45 deg
  // A low-pass peaks at the lowest evaluated frequency: |H(0.05 Hz)| = -0.0048 dB here.
  EXPECT_NEAR(f.peak_magnitude_db, db(first_order_h(a, 0.05)), 1e-9);
  EXPECT_DOUBLE_EQ(f.peak_frequency, 0.05);
}

TEST(FrequencyResponse, ResonatorPeakBandwidthAndPhase) {
  // Poles at 2 Hz with damping ~0.2: a +8 dB resonance before the roll-off.
  const double wn = 2.0 * kPi * 2.0, zeta = 0.2;
  const Resonator sys(std::exp(-zeta * wn * kTs), wn * std::sqrt(1.0 - zeta * zeta) * kTs);
  const std::vector<double> u = chirp_record();
  const FrequencyResponse h =
      estimate_frequency_response(u, sys.run(u), kTs, log_frequencies(0.05, 8.0, 400));
  for (std::size_t i = 0; i < h.size(); ++i) {
    const C want = sys.h(h.frequency[i]);
    // The ringing left beyond the record: the output at the sweep's end (|H(8 Hz)| 100 N ~ 10 N)
    // decays as e^{-zeta w_n t}, e^{-7.5} after the 3 s rest, so the lost tail is ~10 N
    // e^{-7.5} / (zeta w_n) = 2e-3 N s against |Y| ~ 100 N s: 2e-5 relative; 1e-4 bounds it.
    EXPECT_LT(std::abs(h.response[i] - want) / std::abs(want), 1e-4) << h.frequency[i] << " Hz";
  }
  // The exact figures of the discrete system, by a dense sweep and bisection.
  double peak = -1e9;
  for (double fq = 0.05; fq <= 8.0; fq += 1e-4) peak = std::max(peak, db(sys.h(fq)));
  double lo = 2.0, hi = 8.0;  // |H| is above -3 dB at 2 Hz (the peak), below at 8 Hz
  for (int i = 0; i < 60; ++i) ((db(sys.h(0.5 * (lo + hi))) > -3.0) ? lo : hi) = 0.5 * (lo + hi);
  const ClosedLoopFigures f = closed_loop_figures(h);
  // The 400-point grid steps 1.3 % in f: the sampled peak of a resonance this wide (half-power
  // width ~2 zeta f_n = 0.8 Hz, 20x a step) is within 0.05 dB of the true one.
  EXPECT_NEAR(f.peak_magnitude_db, peak, 0.05);
  EXPECT_GT(f.peak_magnitude_db, 7.0);
  EXPECT_NEAR(f.bandwidth, lo, 0.005 * lo);
  const double phase_c = std::arg(sys.h(lo)) * 180.0 / kPi - 360.0 * (std::arg(sys.h(lo)) > 0);
  EXPECT_NEAR(f.phase_at_cutoff_deg, phase_c, 1.0);
}

TEST(FrequencyResponse, DelayPhaseUnwrapsPastMinus180) {
  // A pure 200-sample delay: |H| = 1, phase -360 f 0.2 deg, -576 deg at 8 Hz: past -180 deg
  // twice, so the unwrapping is what is tested.
  const std::vector<double> u = chirp_record();
  std::vector<double> y(u.size(), 0.0);
  for (std::size_t i = 200; i < u.size(); ++i) y[i] = u[i - 200];
  const FrequencyResponse h =
      estimate_frequency_response(u, y, kTs, log_frequencies(0.05, 8.0, 400));
  const std::vector<double> ph = h.phase_deg();
  for (std::size_t i = 0; i < h.size(); ++i) {
    EXPECT_NEAR(std::abs(h.response[i]), 1.0, 1e-9);
    EXPECT_NEAR(ph[i], -360.0 * h.frequency[i] * 0.2, 1e-6);
  }
}

TEST(FrequencyResponse, NoiseOfThePotentiometerBarelyMovesIt) {
  // The first-order filter with 0.3 N rms white noise on its output (the force sensor's noise):
  // |N(f)| ~ 0.3 sqrt(35000) T_s = 0.056 N s against |U(f)| ~ 100 N s (A / 2 over the root of
  // the sweep rate): the error of H is ~6e-4 in absolute terms (not relative to |H|, which is
  // 0.18 at 8 Hz), twice that at the sweep's ends where |U| halves; 5e-3 is 4 of those sigmas.
  const double a = std::exp(-2.0 * kPi * 1.5 * kTs);
  const std::vector<double> u = chirp_record();
  std::vector<double> y = first_order(u, a);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 0.3);
  for (double& v : y) v += noise(rng);
  const FrequencyResponse h =
      estimate_frequency_response(u, y, kTs, log_frequencies(0.05, 8.0, 200));
  for (std::size_t i = 0; i < h.size(); ++i) {
    const C want = first_order_h(a, h.frequency[i]);
    EXPECT_LT(std::abs(h.response[i] - want), 5e-3) << h.frequency[i] << " Hz";
    EXPECT_GT(h.input_magnitude[i], 30.0);  // the chirp excites every evaluated frequency
  }
}

TEST(FrequencyResponse, RefusesMismatchedRecords) {
  EXPECT_THROW(estimate_frequency_response({1.0, 2.0}, {1.0}, kTs, {1.0}), std::invalid_argument);
  EXPECT_THROW(log_frequencies(0.0, 1.0, 10), std::invalid_argument);
  const FrequencyResponse below = [] {
    FrequencyResponse h;
    h.frequency = {1.0, 2.0};
    h.response = {0.5, 0.4};  // starts below -3 dB: no bandwidth to read
    return h;
  }();
  EXPECT_TRUE(std::isnan(closed_loop_figures(below).bandwidth));
}

config::RunConfig paper() {
  return config::load_run_config(std::string(SEACTL_CONFIG_DIR) + "/srpar/run_paper.yaml");
}

/// The product's run file (the rig design on the rig drive), without its telemetry log.
config::RunConfig product() {
  config::RunConfig rc =
      config::load_run_config(std::string(SEACTL_CONFIG_DIR) + "/srpar/run_default.yaml");
  rc.telemetry.enabled = false;
  return rc;
}

/// A lock-in reading of the force loop at one frequency: a 100 N sine for `cycles` whole
/// periods after 4 s of settling, F_s against F_d by their Fourier coefficients.
C sine_response(const config::RunConfig& base, OperationMode mode, double f, int cycles) {
  ChirpOptions o;
  o.amplitude = 100.0;
  config::RunConfig rc = force_chirp_config(base, mode, o);
  rc.controller.srpar.force_reference = SignalProfile{};
  rc.controller.srpar.force_reference.type = SignalProfile::Type::kSine;
  rc.controller.srpar.force_reference.amplitude = 100.0;
  rc.controller.srpar.force_reference.frequency = f;
  const double settle = 4.0, span = cycles / f;
  rc.loop.duration = settle + span + 0.01;
  const SrparRun r = record_srpar_run(rc);
  EXPECT_TRUE(r.completed()) << r.run.stop_reason;
  C su = 0.0, sy = 0.0;
  const auto b = static_cast<std::size_t>(std::llround(settle / kTs));
  const auto e = b + static_cast<std::size_t>(std::llround(span / kTs));
  for (std::size_t i = b; i < e && i < r.trace.size(); ++i) {
    const C z = std::polar(1.0, -2.0 * kPi * f * r.trace.t[i]);
    su += r.trace.force_reference[i] * z;
    sy += r.trace.force[i] * z;
  }
  return sy / su;
}

TEST(ForceChirp, AgreesWithSteadySineTestsOnTheSimulatedRig) {
  // The chirp's estimate against the steady-state response to sines at 0.5, 1 and 2 Hz, on the
  // paper preset's passive mode (the plant has noise, quantization and a current limit: only a
  // separate measurement can check the estimate there). 0.3 dB and 3 deg: the sine readings'
  // own noise is ~1e-3 (0.3 N rms over thousands of samples), the rest is what the plant's
  // nonlinearity lets differ between a sweep and a steady sine.
  const config::RunConfig base = paper();
  ChirpOptions o;
  o.amplitude = 100.0;
  o.f_end = 4.0;
  o.points = 50;
  const ForceChirpReport r = experiment_force_chirp(base, OperationMode::kPassive, o);
  ASSERT_TRUE(r.completed()) << r.run.stop_reason;
  ASSERT_EQ(r.trace.dropped, 0u);
  std::printf(
      "[ measured ] RR-DMJLS passive (paper preset): |G|max %.2f dB at %.2f Hz, "
      "bandwidth %.3f Hz, phase %.1f deg\n",
      r.figures.peak_magnitude_db, r.figures.peak_frequency, r.figures.bandwidth,
      r.figures.phase_at_cutoff_deg);
  for (double f : {0.5, 1.0, 2.0}) {
    const C sine = sine_response(base, OperationMode::kPassive, f, static_cast<int>(4 * f));
    const C chirp =
        estimate_frequency_response(r.trace.force_reference, r.trace.force, kTs, {f}).response[0];
    std::printf("[ measured ] %.1f Hz: chirp %.2f dB %.1f deg, sine %.2f dB %.1f deg\n", f,
                db(chirp), std::arg(chirp) * 180 / kPi, db(sine), std::arg(sine) * 180 / kPi);
    EXPECT_NEAR(db(chirp), db(sine), 0.3) << f << " Hz";
    EXPECT_NEAR(std::arg(chirp / sine) * 180.0 / kPi, 0.0, 3.0) << f << " Hz";
  }
  // Integral action: F_s / F_d -> 1 at low frequency: within 0.2 dB at 0.05 Hz, where a loop
  // of ~0.8 Hz bandwidth lags by about atan(0.05 / 0.8) = 3.6 deg (10 deg allowed).
  EXPECT_NEAR(r.response.magnitude_db(0), 0.0, 0.2);
  EXPECT_LT(r.response.phase_deg()[0], 0.0);
  EXPECT_GT(r.response.phase_deg()[0], -10.0);
  // Issue 21 item 4: the paper's design on its idealized drive holds the current at the limit
  // for most of the sweep (measured: about 90 % of the samples): the curve is measured, for the
  // comparison above, but no figure is given, and the check names the limit.
  EXPECT_FALSE(r.limits.ok);
  EXPECT_GT(r.limits.current_limited, r.trace.size() / 2);
  EXPECT_NE(r.limits.why.find("at the current limit"), std::string::npos) << r.limits.why;
  EXPECT_TRUE(std::isnan(r.figures.bandwidth));
  EXPECT_TRUE(std::isnan(r.figures.peak_magnitude_db));
}

// The product's design at 5 N to 40 Hz (the rig drive, its current and velocity loops, the
// CANopen delay): no limit binds, so the figures are given; at 20 N the I2t watchdog stops the
// run below 40 Hz (measured: 0.8 of fold-back near 30 Hz) and there are none.
TEST(ForceChirp, GivesFiguresOnlyWhereNoLimitBound) {
  const config::RunConfig base = product();
  ChirpOptions o;
  o.f_end = 40.0;
  o.amplitude = 5.0;
  o.points = 80;
  const ForceChirpReport small = experiment_force_chirp(base, OperationMode::kFixed, o);
  ASSERT_TRUE(small.completed()) << small.run.stop_reason;
  std::printf(
      "[ measured ] rig design fixed, 5 N to 40 Hz: peak %.2f dB at %.2f Hz, bandwidth "
      "%.2f Hz, peak current %.2f A, I2t %.3f\n",
      small.figures.peak_magnitude_db, small.figures.peak_frequency, small.figures.bandwidth,
      small.limits.peak_current, small.limits.peak_i2t);
  EXPECT_TRUE(small.limits.ok) << small.limits.why;
  EXPECT_EQ(small.limits.current_limited + small.limits.voltage_limited +
                small.limits.setpoint_rate_limited + small.limits.law_limited,
            0u);
  EXPECT_TRUE(std::isfinite(small.figures.peak_magnitude_db));
  // With the profile's rate fed forward D samples early the loop follows to 40 Hz: no -3 dB
  // point (NaN) and a peak below +3 dB (measured: +1.7 dB at 15.6 Hz).
  EXPECT_TRUE(std::isnan(small.figures.bandwidth));
  EXPECT_LT(small.figures.peak_magnitude_db, 3.0);
  o.amplitude = 20.0;
  const ForceChirpReport large = experiment_force_chirp(base, OperationMode::kFixed, o);
  EXPECT_FALSE(large.completed());
  EXPECT_FALSE(large.limits.ok);
  EXPECT_NE(large.limits.why.find("I2t"), std::string::npos) << large.limits.why;
  EXPECT_TRUE(std::isnan(large.figures.peak_magnitude_db));
}

TEST(ForceChirp, IsBitIdenticalForTheSameSeed) {
  ChirpOptions o;
  o.amplitude = 100.0;
  o.f_end = 4.0;
  o.sweep_time = 6.0;
  o.points = 20;
  const ForceChirpReport a = experiment_force_chirp(paper(), OperationMode::kResistive, o);
  const ForceChirpReport b = experiment_force_chirp(paper(), OperationMode::kResistive, o);
  ASSERT_TRUE(a.completed() && b.completed());
  ASSERT_EQ(a.trace.force, b.trace.force);
  for (std::size_t i = 0; i < a.response.size(); ++i) {
    EXPECT_EQ(a.response.response[i], b.response.response[i]);
  }
}

TEST(ImpedanceChirp, RendersTheVirtualStiffnessAtLowFrequency) {
  // K_v = 15 N m/rad, B_v = 0 (Fig. 12): far below the force loop's bandwidth the platform
  // renders J F_s = K_v phi_e; 10 % at 0.05 Hz is the impedance experiment's tolerance
  // (closed_loop_test: K_r within 1.5 of 15 at 0.25 Hz).
  // On the product's design at 0.05 rad, where no limit binds (the paper preset at 0.2 rad holds
  // the current at its limit: no figures there).
  ChirpOptions o;
  o.amplitude = 0.05;
  o.f_end = 4.0;
  o.points = 40;
  const ImpedanceChirpReport r =
      experiment_impedance_chirp(product(), OperationMode::kResistive, 0.0, o);
  ASSERT_TRUE(r.completed()) << r.run.stop_reason;
  std::printf(
      "[ measured ] impedance chirp resistive: |Z| %.2f N m/rad at %.2f Hz, within 10 %% "
      "up to %.2f Hz, force error at 1 Hz %.1f %%\n",
      r.stiffness_low, o.f_lo, r.flat_until, r.force_error_at_1hz);
  EXPECT_TRUE(r.limits.ok) << r.limits.why;
  EXPECT_NEAR(r.stiffness_low, r.kv, 0.1 * r.kv);
  EXPECT_TRUE(std::isfinite(r.force_error_at_1hz));
  // And the same sweep at 0.2 rad on the paper preset: the current limit binds, no figures.
  o.amplitude = 0.2;
  const ImpedanceChirpReport p =
      experiment_impedance_chirp(paper(), OperationMode::kResistive, 0.0, o);
  EXPECT_FALSE(p.limits.ok);
  EXPECT_GT(p.limits.current_limited, 0u);
  EXPECT_TRUE(std::isnan(p.stiffness_low));
}

TEST(NyquistCurves, EachCurvesMsIsItsDistanceToMinusOne) {
  // Ms = 1 / min |1 + L|: read off the exported 2000-point curve it must agree with the
  // analysis' 12,000-point sweep (over other, w_n-relative bounds). With spring damping the
  // closest approach is a smooth minimum that a 0.6 % step in w finds to well under 2 %; with
  // h = 0 the resonance is undamped and its peak is as sharp as the grid, so both readings are
  // samples of a spike: there the curve is only required to stay finite.
  const NyquistReport r = nyquist_curves(10, 3, std::nullopt, 2000);
  ASSERT_EQ(r.inner.size(), 27u);
  for (const auto* loops : {&r.inner, &r.outer}) {
    for (const NyquistCurve& c : *loops) {
      double closest = 1e300;
      for (const C& l : c.loop) closest = std::min(closest, std::abs(1.0 + l));
      ASSERT_GT(closest, 0.0);
      if (c.spring_damping == 0.0) continue;
      EXPECT_NEAR(1.0 / closest, c.ms, 0.02 * c.ms)
          << "J " << c.link_inertia << " f " << c.motor_friction << " h " << c.spring_damping;
    }
  }
  // The inner loop keeps out of the Ms = 1.4 circle over the box (Sec. 3.3, Fig. 6).
  EXPECT_LT(r.max_inner_ms, 1.4);
}

}  // namespace
}  // namespace seactl::experiments
