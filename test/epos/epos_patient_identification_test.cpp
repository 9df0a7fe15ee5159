// seactl identify patient over CANopen (issue 21: "the same on the virtual EPOS"): the run's
// EPOS backend against the virtual EPOS4 (its maxon dictionary, the unix: hub), in lock-step,
// one virtual drive per mode whose plant holds the simulated person in that mode (as the
// simulated backend holds its own), the person half as stiff as the run's patient file says.
// The ankle reads as on the simulated backend.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "../support/virtual_rig.h"
#include "seactl/config/patient.h"
#include "seactl/experiments/patient_identification.h"

namespace seactl {
namespace {

using experiments::AnkleModeIdentification;
using experiments::PatientIdentification;
using experiments::PatientIdentificationOptions;
using test::VirtualRig;

void print(const char* what, const AnkleModeIdentification& m) {
  std::printf(
      "[ measured ] %s, %s: K_h %.3f +- %.3f, J_h %.5f +- %.5f, C_h %.4f +- %.4f; fit %.2f %% "
      "rms; current %.2f A, I2t %.3f%s%s\n",
      what, std::string(mode_name(m.mode)).c_str(), m.stiffness.value, m.stiffness.ci95,
      m.inertia.value, m.inertia.ci95, m.damping.value, m.damping.ci95,
      100.0 * m.load.rms_relative_error, m.limits.peak_current, m.limits.peak_i2t, m.ok ? "" : ": ",
      m.why.c_str());
}

TEST(EposPatientIdentification, OverCanopenTheAnkleReadsAsOnTheSimulator) {
  config::RunConfig base = test::lockstep_run_config("srpar/run_default.yaml", 1.0);
  const Patient half =
      config::load_patient(
          std::string(SEACTL_CONFIG_DIR) + "/srpar/simulated/table1_subject_half_stiffness.yaml",
          base.sample_time())
          .patient;
  base.sim.patient = half;
  const PatientIdentification sim =
      experiments::identify_srpar_patient(base, PatientIdentificationOptions{});
  ASSERT_TRUE(sim.ok);
  for (std::size_t i = 0; i < sim.modes.size(); ++i) {
    const OperationMode mode = sim.modes[i].mode;
    PatientIdentificationOptions o;
    o.modes = {mode};
    VirtualRig rig(experiments::patient_identification_config(base, mode, o));
    const PatientIdentification epos =
        experiments::identify_srpar_patient(test::epos_config(base, rig.spec()), o);
    ASSERT_EQ(epos.modes.size(), 1u);
    const AnkleModeIdentification &e = epos.modes[0], &s = sim.modes[i];
    print("sim backend", s);
    print("EPOS backend", e);
    EXPECT_TRUE(e.ok) << e.why;
    EXPECT_TRUE(e.limits.ok) << e.limits.why;
    const AnkleImpedance& truth = half.mode(mode);
    // The simulated person's ankle within the EPOS run's own interval, and that interval as
    // narrow as the goal's 5 % (K_h) allows.
    EXPECT_NEAR(e.stiffness.value, truth.stiffness, e.stiffness.ci95) << mode_name(mode);
    EXPECT_LT(e.stiffness.ci95, 0.05 * truth.stiffness) << mode_name(mode);
    EXPECT_NEAR(e.inertia.value, truth.inertia, e.inertia.ci95) << mode_name(mode);
    EXPECT_NEAR(e.damping.value, truth.damping, e.damping.ci95) << mode_name(mode);
  }
}

}  // namespace
}  // namespace seactl
