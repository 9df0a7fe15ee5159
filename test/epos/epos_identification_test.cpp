// seactl identify over CANopen (issue 21): the run's EPOS backend against the virtual EPOS4 (its
// maxon dictionary, the unix: hub), in lock-step. The drive's response and the spring read as
// on the simulated backend; the virtual drive's foot plate left free (the patient of the run
// file, not the locked plate of the procedure) is refused.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "../support/virtual_rig.h"
#include "seactl/experiments/drive_identification.h"

namespace seactl {
namespace {

using test::VirtualRig;

void print(const char* what, const experiments::SrparIdentification& id) {
  std::printf(
      "[ measured ] %s: gain %.4f, bandwidth %.1f +- %.1f Hz, equivalent delay %.3f samples (%g "
      "transport + %d), K_s %.0f +- %.0f N/m, deflection per travel %.4f, peak current %.2f A\n",
      what, id.drive.gain.value, id.drive.bandwidth.value, id.drive.bandwidth.ci95,
      id.equivalent_delay_samples, id.record.transport_samples, id.drive_delay_samples,
      id.spring_stiffness.value, id.spring_stiffness.ci95, id.record.deflection_share,
      id.record.peak_current);
}

TEST(EposIdentification, OverCanopenTheDriveAndTheSpringReadAsOnTheSimulator) {
  const config::RunConfig base = test::lockstep_run_config("srpar/run_default.yaml", 1.0);
  const experiments::DriveIdentificationOptions o;
  const experiments::SrparIdentification sim = experiments::identify_srpar(base, o);
  print("sim backend", sim);
  // The virtual drive simulates its run file's plant: its plate locked as the procedure says.
  config::RunConfig locked = base;
  locked.sim.mode_switching.times = {0.0};
  locked.sim.mode_switching.modes = {OperationMode::kFixed};
  locked.sim.patient_voluntary_torque = false;
  // run_default's sim.command_delay 1 is left in: it is the simulated backend's stand-in for
  // the CANopen exchange, which the virtual drive makes for real, so its plant runs none of its
  // own (it counted the sample twice: the open loop read 4.078 samples, one more than the
  // simulator's 3.100 on the same file; docs/identification.md, "Over CANopen"). This is the
  // delay check of the EPOS path on run_default.yaml: the open loop, no switch to confound it.
  ASSERT_EQ(locked.sim.command_delay, 1);
  VirtualRig rig(locked);
  const experiments::SrparIdentification epos =
      experiments::identify_srpar(test::epos_config(locked, rig.spec()), o);
  print("EPOS backend", epos);
  ASSERT_FALSE(epos.record.limits_bound) << epos.record.limits;
  EXPECT_FALSE(epos.record.platform_moved);
  EXPECT_EQ(epos.record.transport_samples, 1.0);  // the EPOS applies an RPDO at the next SYNC
  EXPECT_EQ(epos.drive_delay_samples, sim.drive_delay_samples);
  // The goal's tolerances (delay 0.5 sample, K_s 5 %); the bandwidth within the 5 % that the
  // simulator's own figure holds between excitations (drive_identification_test.cpp). The
  // potentiometer in whole mV over CANopen and the noise drawn one sample apart are what differ.
  EXPECT_NEAR(epos.equivalent_delay_samples, sim.equivalent_delay_samples, 0.5);
  EXPECT_NEAR(epos.spring_stiffness.value, 320000.0, 0.05 * 320000.0);
  EXPECT_NEAR(epos.drive.bandwidth.value, sim.drive.bandwidth.value,
              0.05 * sim.drive.bandwidth.value);
}

TEST(EposIdentification, AVirtualDriveWhosePlateIsFreeIsRefused) {
  // The run file's patient as it is (resistive, then passive from 5 s): the plate moves.
  const config::RunConfig base = test::lockstep_run_config("srpar/run_default.yaml", 1.0);
  VirtualRig rig(base);
  const experiments::SrparIdentification id = experiments::identify_srpar(
      test::epos_config(base, rig.spec()), experiments::DriveIdentificationOptions{});
  print("free plate", id);
  EXPECT_TRUE(id.record.platform_moved);
  EXPECT_LT(id.record.deflection_share, 0.5);
}

}  // namespace
}  // namespace seactl
