// The rig-like drive: a real EPOS's current and velocity loops on the RE 40's winding, the
// supply and I2t limits, exact integration between the drive's ticks, and the CANopen command
// delay of the simulated backend.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "rig_fixtures.h"
#include "seactl/hal/sim/srpar_rig_plant.h"
#include "seactl/hal/sim/srpar_sim_backend.h"

namespace seactl::hal::sim {
namespace {

config::SrparRig rig() { return *test::srpar_default().srpar; }

TEST(RigDrive, VelocityLoopSettlesOnTheSetPointWithoutTheCurrentLimit) {
  // A 20 rad/s set-point step, passive patient: the 60 Hz velocity loop settles in tens of
  // milliseconds. The drive sees 3.14 rad/s per encoder count at 1 kHz: the true speed
  // wanders around the set-point by a fraction of that, so the mean of the last 200 ms must sit
  // within 0.2 rad/s (the loop's integral action removes the C_m drag) and its RMS deviation
  // below 1 rad/s.
  const config::SrparRig r = rig();
  SrparRigPlant p(r.platform, r.patient, 1);
  p.set_mode(OperationMode::kPassive);
  std::vector<double> w;
  double worst_fraction = 0.0;
  for (int k = 0; k < 600; ++k) {
    p.step(20.0, 0.0, PowerStage::kVelocityLoop);
    w.push_back(p.motor_velocity());
    worst_fraction = std::max(worst_fraction, p.current_limited_fraction());
  }
  double mean = 0.0, sq = 0.0;
  for (std::size_t k = 400; k < 600; ++k) mean += w[k] / 200.0;
  for (std::size_t k = 400; k < 600; ++k) sq += (w[k] - mean) * (w[k] - mean) / 200.0;
  EXPECT_NEAR(mean, 20.0, 0.2);
  EXPECT_LT(std::sqrt(sq), 1.0);
  EXPECT_EQ(worst_fraction, 0.0);  // a 20 rad/s step needs ~0.3 A s of impulse, not 25 A
  // Reached 90 % of the step within 30 ms (crossover 60 Hz: time constant ~2.7 ms, plus the
  // velocity filter and the loop's sampling).
  std::size_t k90 = 0;
  while (k90 < w.size() && w[k90] < 18.0) ++k90;
  EXPECT_LT(k90, 30u);
}

TEST(RigDrive, ProfileVelocityModeRampsTheSetPointAtTheProfileAcceleration) {
  // PVM (EPOS2): a 40 rad/s step with 0x6083 at 2,000 rad/s^2 reaches the motor as a 20 ms ramp.
  // The velocity loop follows a ramp with a constant lag (type 1 with integral action: ~the
  // closed loop's 3 ms), so the motor passes 20 rad/s (half the step) near 10 ms + 3 ms, and 90 %
  // of the step after the ramp's 18 ms; the platform's own 27,400 rad/s^2 does both within the
  // velocity loop's ~10 ms.
  config::SrparRig r = rig();
  const auto crossing = [&](double accel, double level) {
    r.platform.drive.profile_acceleration = accel;
    SrparRigPlant p(r.platform, r.patient, 1);
    p.set_mode(OperationMode::kPassive);
    for (int k = 0; k < 200; ++k) {
      p.step(40.0, 0.0, PowerStage::kVelocityLoop);
      if (p.motor_velocity() >= level) return k + 1;  // [ms]
    }
    return 1000;
  };
  const int half_slow = crossing(2000.0, 20.0), ninety_slow = crossing(2000.0, 36.0);
  const int half_fast = crossing(27400.0, 20.0);
  EXPECT_GE(half_slow, 10);  // not before the ramp itself gets there
  EXPECT_LE(half_slow, 16);
  EXPECT_GE(ninety_slow, 18);
  EXPECT_LE(half_fast, 8);
  EXPECT_GT(half_slow - half_fast, 5);
}

TEST(RigDrive, WindingFollowsOhmAndBackEmfInSteadyState) {
  // At constant speed the current loop holds v = R i + K_t w (di/dt = 0) and the velocity loop
  // makes K_t i balance the drag C_m w (rad/s at the motor; no spring force at a free foot in
  // the passive mode once the ankle has settled it is small): checked to 2 %.
  const config::SrparRig r = rig();
  SrparRigPlant p(r.platform, r.patient, 1);
  p.set_mode(OperationMode::kPassive);
  for (int k = 0; k < 1500; ++k) p.step(30.0, 0.0, PowerStage::kVelocityLoop);
  const double w = p.motor_velocity(), i = p.current();
  const double v_expected = r.platform.winding.resistance * i + r.platform.torque_constant * w;
  EXPECT_NEAR(p.voltage(), v_expected, 0.02 * std::abs(v_expected) + 0.02);
}

TEST(RigDrive, SupplyAndCurrentLimitThenI2tFoldBackAtTheThermalTime) {
  // 500 rad/s asked of a motor whose drag C_m w alone needs 47 A there: the current sits at the
  // 25 A peak. The I2t state, the winding's mean-square current through its 41.6 s time
  // constant, reaches the rated 5.77^2 A^2 at t = -tau ln(1 - I_r^2 / I_p^2) = 2.28 s; from
  // then on the current is folded back to the rated 5.77 A. Checked to 2 % of that time (the
  // current stays at the peak within the current loop's ripple until then).
  const config::SrparRig r = rig();
  SrparRigPlant p(r.platform, r.patient, 1);
  p.set_mode(OperationMode::kPassive);
  const double tau = r.platform.winding.thermal_time_constant;
  const double ir = r.platform.winding.rated_current, ip = r.platform.drive.current_limit;
  const double t_fold = -tau * std::log(1.0 - ir * ir / (ip * ip));
  double t_seen = -1.0;
  for (int k = 0; k < 4000; ++k) {
    p.step(500.0, 0.0, PowerStage::kVelocityLoop);
    if (k > 100 && k < 2000) {
      EXPECT_GT(p.current_limited_fraction(), 0.99) << k;
    }
    if (t_seen < 0.0 && p.drive().folded_back()) t_seen = (k + 1) * 1e-3;
    EXPECT_LE(p.max_abs_current(), ip * 1.02) << k;
  }
  EXPECT_NEAR(t_seen, t_fold, 0.02 * t_fold);
  EXPECT_NEAR(p.current(), ir, 0.05 * ir);
  EXPECT_LE(std::abs(p.voltage()), r.platform.rig_drive.supply_voltage + 1e-12);
}

TEST(RigDrive, TimeAtTheLimitDoesNotDependOnTheIntegrationStep) {
  // Each drive tick is integrated exactly; subdividing it changes nothing but rounding: the
  // time at the current limit over a saturating run is the same with 1, 2 and 8 sub-steps.
  const config::SrparRig r = rig();
  std::vector<double> limited;
  std::vector<double> final_force;
  for (int sub : {1, 2, 8}) {
    SrparRigPlant p(r.platform, r.patient, sub);
    p.set_mode(OperationMode::kResistive);
    double t = 0.0;
    for (int k = 0; k < 2000; ++k) {
      p.step(300.0 * std::sin(2.0 * std::numbers::pi * 5.0 * k * 1e-3), 0.0,
             PowerStage::kVelocityLoop);
      t += p.current_limited_fraction() * 1e-3;
    }
    limited.push_back(t);
    final_force.push_back(p.spring_force());
  }
  ASSERT_GT(limited[0], 0.05);  // the run does saturate
  for (std::size_t i = 1; i < limited.size(); ++i) {
    EXPECT_NEAR(limited[i], limited[0], 1e-12);
    EXPECT_NEAR(final_force[i], final_force[0], 1e-6 * std::abs(final_force[0]) + 1e-9);
  }
}

TEST(RigDrive, PowerStageOffCarriesNoCurrent) {
  const config::SrparRig r = rig();
  SrparRigPlant p(r.platform, r.patient, 1);
  p.set_mode(OperationMode::kPassive);
  for (int k = 0; k < 100; ++k) p.step(50.0, 0.0, PowerStage::kVelocityLoop);
  ASSERT_GT(std::abs(p.motor_velocity()), 10.0);
  const double w0 = std::abs(p.motor_velocity());
  for (int k = 0; k < 100; ++k) {
    p.step(50.0, 0.0, PowerStage::kOff);
    EXPECT_EQ(p.current(), 0.0);
  }
  EXPECT_LT(std::abs(p.motor_velocity()), w0);  // coasting down against the drag
}

TEST(SimBackend, CommandDelayShiftsThePlantByExactlyOneSample) {
  // CANopen: the command written in cycle k is applied at SYNC k+1. The same command sequence
  // with command_delay 1 gives the delay-0 trajectory shifted by one sample, exactly.
  config::RunConfig rc = test::srpar_default();
  for (auto model : {config::SimDriveModel::kPaper, config::SimDriveModel::kRig}) {
    std::vector<std::vector<double>> force(2);
    for (int delay : {0, 1}) {
      config::SimOptions o = rc.sim;
      o.drive_model = model;
      o.command_delay = delay;
      o.quantize = false;
      o.potentiometer_noise = 0.0;
      SrparSimBackend hw(*rc.srpar, o);
      ASSERT_EQ(hw.configure_all(), HalStatus::kOk);
      ASSERT_EQ(hw.activate_all(), HalStatus::kOk);
      ASSERT_EQ(hw.drive().enable(), HalStatus::kOk);
      for (int k = 0; k < 300; ++k) {
        hw.drive().write({k >= 10 ? 40.0 : 0.0});
        hw.sync();
        force[static_cast<std::size_t>(delay)].push_back(hw.plant().spring_force());
      }
    }
    for (int k = 11; k < 300; ++k) {
      ASSERT_EQ(force[1][static_cast<std::size_t>(k)], force[0][static_cast<std::size_t>(k - 1)])
          << k;
    }
    EXPECT_NE(force[0][50], force[1][50]);
  }
}

}  // namespace
}  // namespace seactl::hal::sim
