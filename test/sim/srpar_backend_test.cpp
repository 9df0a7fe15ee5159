// The simulated SRPAR as the loop sees it: sensors, delay, drive states, mode switching.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "rig_fixtures.h"
#include "seactl/hal/sim/srpar_sim_backend.h"

namespace seactl::hal::sim {
namespace {

config::SimOptions quiet(config::SimOptions o) {
  o.quantize = false;
  o.potentiometer_noise = 0.0;
  o.measurement_delay = 0;
  return o;
}

void start(SrparSimBackend& hw) {
  ASSERT_EQ(hw.configure_all(), HalStatus::kOk);
  ASSERT_EQ(hw.activate_all(), HalStatus::kOk);
  ASSERT_EQ(hw.drive().enable(), HalStatus::kOk);
}

TEST(SrparSim, NoiseFreeSensorsReadTheTruth) {
  const config::RunConfig rc = test::srpar_default();
  SrparSimBackend hw(*rc.srpar, quiet(rc.sim));
  start(hw);
  for (int k = 0; k < 800; ++k) {
    EncoderSample e;
    PotentiometerSample p;
    ASSERT_EQ(hw.motor_encoder().read(e), HalStatus::kOk);
    ASSERT_EQ(hw.spring_potentiometer()->read(p), HalStatus::kOk);
    EXPECT_NEAR(e.angle, hw.plant().motor_angle(), 1e-12);
    EXPECT_NEAR(p.deflection, hw.plant().spring_deflection(), 1e-15);
    EXPECT_EQ(e.sample, hw.sample());
    hw.drive().write({60.0 * std::cos(2.0 * std::numbers::pi * 0.5 * k * 1e-3)});
    hw.sync();
  }
}

TEST(SrparSim, QuantizedSensorsStayWithinOneStep) {
  const config::RunConfig rc = test::srpar_default();
  config::SimOptions o = quiet(rc.sim);
  o.quantize = true;
  SrparSimBackend hw(*rc.srpar, o);
  start(hw);
  const auto& pot = rc.srpar->platform.spring_potentiometer;
  const double lsb = pot.supply_voltage / static_cast<double>((1 << pot.adc_bits) - 1);
  const double cal_travel = pot.travel;
  const LogTaperCalibration cal(pot.supply_voltage, cal_travel, pot.taper_base);
  for (int k = 0; k < 2000; ++k) {
    EncoderSample e;
    PotentiometerSample p;
    ASSERT_EQ(hw.motor_encoder().read(e), HalStatus::kOk);
    ASSERT_EQ(hw.spring_potentiometer()->read(p), HalStatus::kOk);
    const double err_angle = hw.plant().motor_angle() - e.angle;
    EXPECT_GE(err_angle, 0.0);  // a counter floors
    EXPECT_LT(err_angle, hw.motor_encoder().radians_per_count());
    // Half an LSB in volts, over the local slope of the taper, bounds the deflection error.
    const double x = hw.plant().spring_deflection();
    EXPECT_LE(std::abs(p.deflection - x), 0.5 * lsb / cal.sensitivity(x - 0.5e-4) + 1e-12);
    hw.drive().write({40.0 * std::sin(2.0 * std::numbers::pi * 1.0 * k * 1e-3)});
    hw.sync();
  }
}

TEST(SrparSim, OneSampleOfDelay) {
  const config::RunConfig rc = test::srpar_default();
  config::SimOptions o = quiet(rc.sim);
  o.measurement_delay = 1;
  SrparSimBackend hw(*rc.srpar, o);
  start(hw);
  double previous_angle = hw.plant().motor_angle();
  for (int k = 0; k < 300; ++k) {
    hw.drive().write({30.0});
    hw.sync();
    EncoderSample e;
    ASSERT_EQ(hw.motor_encoder().read(e), HalStatus::kOk);
    EXPECT_NEAR(e.angle, previous_angle, 1e-12);
    EXPECT_EQ(e.sample, hw.sample() - 1);
    previous_angle = hw.plant().motor_angle();
  }
}

TEST(SrparSim, NoiseIsSeededAndHasTheConfiguredSpread) {
  const config::RunConfig rc = test::srpar_default();
  config::SimOptions o = rc.sim;
  o.quantize = false;
  o.potentiometer_noise = 0.002;
  const auto run = [&](std::uint64_t seed) {
    o.seed = seed;
    SrparSimBackend hw(*rc.srpar, o);
    start(hw);
    std::vector<double> v;
    for (int k = 0; k < 20000; ++k) {
      PotentiometerSample p;
      hw.spring_potentiometer()->read(p);
      v.push_back(p.voltage - hw.spring_potentiometer()->calibration().deflection_to_voltage(
                                  hw.plant().spring_deflection()));
      hw.sync();
    }
    return v;
  };
  const auto a = run(5), b = run(5), c = run(6);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  double mean = 0.0, sq = 0.0;
  for (double x : a) mean += x;
  mean /= a.size();
  for (double x : a) sq += (x - mean) * (x - mean);
  const double sd = std::sqrt(sq / (a.size() - 1));
  // 20,000 samples: the sample s.d. is within 3 % of sigma (5 standard errors).
  EXPECT_NEAR(sd, 0.002, 0.03 * 0.002);
  EXPECT_NEAR(mean, 0.0, 5.0 * 0.002 / std::sqrt(20000.0));
}

TEST(SrparSim, MarkovChainFollowsEq36) {
  const config::RunConfig rc = test::srpar_default();
  config::SimOptions o = quiet(rc.sim);
  o.mode_switching.type = config::ModeSwitching::Type::kMarkov;
  o.mode_switching.initial_mode = OperationMode::kFixed;
  o.mode_switching.markov_period = 1e-3;  // one transition of P per sample, as Eq. 36 is meant
  SrparSimBackend hw(*rc.srpar, o);
  start(hw);
  hw.drive().disable();
  Eigen::Matrix3d counts = Eigen::Matrix3d::Zero();
  OperationMode prev = hw.mode();
  bool left_fixed = false;
  for (int k = 0; k < 200000; ++k) {
    hw.sync();
    const OperationMode now = hw.mode();
    counts(mode_index(prev), mode_index(now)) += 1.0;
    if (prev == OperationMode::kFixed && now != OperationMode::kFixed) left_fixed = true;
    if (left_fixed) {
      ASSERT_NE(now, OperationMode::kFixed) << "Eq. 36: fixed is transient";
    }
    prev = now;
  }
  const Eigen::Matrix3d& p = rc.srpar->patient.transition_matrix;
  for (int i = 1; i < 3; ++i) {  // rows 2 and 3 are visited ~100,000 times each
    const double n = counts.row(i).sum();
    ASSERT_GT(n, 50000.0);
    for (int j = 0; j < 3; ++j) {
      const double phat = counts(i, j) / n;
      const double se = std::sqrt(p(i, j) * (1 - p(i, j)) / n);
      EXPECT_NEAR(phat, p(i, j), 5.0 * se + 1e-12) << "P(" << i + 1 << "," << j + 1 << ")";
    }
  }
}

TEST(SrparSim, ScheduleSwitchesAtItsTimes) {
  const config::RunConfig rc = test::srpar_default();
  config::SimOptions o = quiet(rc.sim);
  o.mode_switching.times = {0.0, 0.25, 0.5};
  o.mode_switching.modes = {OperationMode::kResistive, OperationMode::kPassive,
                            OperationMode::kResistive};
  SrparSimBackend hw(*rc.srpar, o);
  start(hw);
  for (int k = 0; k < 1000; ++k) {
    const double t = hw.time();
    const OperationMode expect = t < 0.25 - 1e-9  ? OperationMode::kResistive
                                 : t < 0.5 - 1e-9 ? OperationMode::kPassive
                                                  : OperationMode::kResistive;
    ASSERT_EQ(hw.mode(), expect) << "t = " << t;
    hw.sync();
  }
}

TEST(SrparSim, ThePatientPushesPerModeThroughItsMuscles) {
  // Table 1's subject: 5 N m in fixed (the loaded foot), a 1 N m 0.05 Hz push in resistive
  // timed from the mode's entry, limp in passive; every change through the 50 ms activation lag.
  const config::RunConfig rc = test::srpar_default();
  config::SimOptions o = quiet(rc.sim);
  o.patient_voluntary_torque = true;  // sim.voluntary_torque: patient
  o.mode_switching.times = {0.0, 1.0, 3.0};
  o.mode_switching.modes = {OperationMode::kFixed, OperationMode::kResistive,
                            OperationMode::kPassive};
  o.disturbance_torque = SignalProfile{};
  SrparSimBackend hw(*rc.srpar, o);
  start(hw);
  const double tau = o.activation_time_constant;  // simulated/table1_subject.yaml
  ASSERT_EQ(tau, 0.05);
  double at_1s = 0.0;
  for (int k = 0; k < 4000; ++k) {
    hw.sync();
    const double t = hw.time(), h = hw.patient_torque();
    if (k == 999) at_1s = h;
    if (t > 0.5 && t < 1.0) {
      EXPECT_NEAR(h, 5.0, 1e-6) << t;  // settled on the load
    }
    if (t > 1.5 && t < 3.0) {
      // The push, lagged: within 0.05 s * d/dt of it (at most 0.016 N m) plus the 5 N m
      // decaying as exp(-(t - 1) / 0.05) (< 1e-3 N m after 0.5 s).
      const double push = std::sin(2.0 * std::numbers::pi * 0.05 * (t - 1.0));
      EXPECT_NEAR(h, push, 0.02) << t;
    }
    if (t > 3.5) {
      EXPECT_NEAR(h, 0.0, 1e-3) << t;  // limp
    }
  }
  EXPECT_NEAR(at_1s, 5.0, 1e-6);  // no step at the change: the lag takes it over
}

TEST(SrparSim, NanCommandNeverReachesThePlant) {
  const config::RunConfig rc = test::srpar_default();
  SrparSimBackend hw(*rc.srpar, quiet(rc.sim));
  start(hw);
  ASSERT_EQ(hw.drive().write({20.0}), HalStatus::kOk);
  EXPECT_EQ(hw.drive().write({std::numeric_limits<double>::quiet_NaN()}),
            HalStatus::kInvalidCommand);
  for (int k = 0; k < 200; ++k) hw.sync();
  EXPECT_TRUE(std::isfinite(hw.plant().spring_force()));
  EXPECT_NEAR(hw.plant().motor_velocity(), 20.0, 0.05);
}

TEST(SrparSim, QuickStopRampsToStandstillAtTheConfiguredDeceleration) {
  const config::RunConfig rc = test::srpar_default();
  SrparSimBackend hw(*rc.srpar, quiet(rc.sim));
  start(hw);
  for (int k = 0; k < 200; ++k) {
    hw.drive().write({100.0});
    hw.sync();
  }
  const double v0 = hw.plant().motor_velocity();
  ASSERT_NEAR(v0, 100.0, 1.0);
  ASSERT_EQ(hw.drive().quick_stop(), HalStatus::kOk);
  const double decel = rc.srpar->platform.drive.quick_stop_deceleration;
  const int ramp_samples = static_cast<int>(std::ceil(v0 / decel / 1e-3));
  for (int k = 0; k < ramp_samples / 2; ++k) {
    hw.drive().write({100.0});  // ignored during quick stop
    hw.sync();
  }
  EXPECT_NEAR(hw.plant().motor_velocity(), v0 / 2.0, 0.05 * v0);
  for (int k = 0; k < ramp_samples; ++k) hw.sync();
  EXPECT_NEAR(hw.plant().motor_velocity(), 0.0, 0.5);
  DriveStatus s;
  hw.drive().read(s);
  EXPECT_EQ(s.state, DriveState::kQuickStopActive);
}

TEST(SrparSim, FaultRemovesTheCurrent) {
  const config::RunConfig rc = test::srpar_default();
  SrparSimBackend hw(*rc.srpar, quiet(rc.sim));
  start(hw);
  for (int k = 0; k < 200; ++k) {
    hw.drive().write({50.0});
    hw.sync();
  }
  hw.sim_drive().inject_fault(0x3210);  // EPOS over-voltage
  hw.sync();
  EXPECT_EQ(hw.plant().current(), 0.0);
  DriveStatus s;
  EXPECT_EQ(hw.drive().read(s), HalStatus::kDeviceFault);
  EXPECT_EQ(s.fault_code, 0x3210u);
}

}  // namespace
}  // namespace seactl::hal::sim
