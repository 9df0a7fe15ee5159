// Every number of a run file has a two-sided physical range (issue 22: one-sided ranges let
// 1e308 or 4e-5 through check-config): a value beyond either end is refused at load with an
// error naming the file, the key, the expected range and its unit. Table-driven: each case is
// one edit of a shipped run file and a phrase of the error it must give.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "../support/config_sandbox.h"
#include "seactl/config/run_config.h"

namespace seactl::config {
namespace {

struct OutOfRange {
  const char* name;
  const char* run;   // the run file edited and loaded, relative to config/
  const char* from;  // text replaced (once in the file)
  const char* to;
  const char* key;   // the key path the error must name
  const char* says;  // the range (and unit) it must state
};

void PrintTo(const OutOfRange& c, std::ostream* os) { *os << c.name; }

constexpr const char* kOpenLoop = "srpar/run_open_loop.yaml";
constexpr const char* kDefault = "srpar/run_default.yaml";
constexpr const char* kRotary = "fourbythree/run_default.yaml";
constexpr const char* kRotaryOpenLoop = "fourbythree/run_open_loop.yaml";
constexpr const char* kMarkov = "srpar/run_markov.yaml";
constexpr const char* kEposVirtual = "srpar/run_epos_virtual.yaml";

const OutOfRange kCases[] = {
    // The reproducers of issue 22.
    {"standstill velocity 1e308", kOpenLoop, "standstill_velocity: 1.0",
     "standstill_velocity: 1e308", "supervisor.standstill_velocity",
     "in (0, 523.6) [rad/s, below the drive's max_speed"},
    {"standstill velocity of the rotary joint beyond its URDF velocity", kRotary,
     "standstill_velocity: 1.0", "standstill_velocity: 3.0", "supervisor.standstill_velocity",
     "in (0, 3) [rad/s, below the URDF velocity limit"},
    {"potentiometer noise 1e308", kOpenLoop, "potentiometer_noise: 0.0005",
     "potentiometer_noise: 1e308", "sim.sensors.potentiometer_noise",
     "[V rms, at most the potentiometer's full scale"},
    {"trajectory frequency 1e308", kDefault, "frequency: 0.25", "frequency: 1e308",
     "controller.reference.trajectory.frequency",
     "in (0, 500) [Hz, below the Nyquist frequency (half the loop rate)]"},
    {"trajectory frequency at Nyquist", kDefault, "frequency: 0.25", "frequency: 500",
     "controller.reference.trajectory.frequency", "in (0, 500) [Hz"},
    {"command frequency 1e308", kOpenLoop, "frequency: 0.5", "frequency: 1e308",
     "controller.command.frequency", "in (0, 500) [Hz, below the Nyquist frequency"},
    {"command phase 1e308", kOpenLoop, "phase: 1.5707963", "phase: 1e308",
     "controller.command.phase", "in [-6.28318530718, 6.28318530718] [rad"},
    {"velocity cutoff 4e-5 Hz", kOpenLoop, "velocity_cutoff: 40.0", "velocity_cutoff: 4e-5",
     "controller.estimator.velocity_cutoff", "in [1, 500) [Hz, from 1 Hz"},
    {"output limit 5e-4 rad/s", kDefault, "output_limit: 523.6", "output_limit: 5e-4",
     "controller.output_limit",
     "in (1, 523.6] [rad/s, above supervisor.standstill_velocity and at most the drive's "
     "max_speed]"},
    {"loop duration 1e-5 s", kOpenLoop, "duration: 5.0", "duration: 1e-5", "loop.duration",
     "in [0.001, 2592000] [s, from one loop period to 30 days"},
    {"rotary max acceleration 1e300", kRotary, "max_acceleration: 2.0", "max_acceleration: 1e300",
     "controller.cascade.trajectory.max_acceleration",
     "[rad/s^2, at most drive.max_torque / (J_m + J_l of the bare link)]"},
    {"inertia estimate rate 1e300", kRotary, "rate: 1.0   ", "rate: 1e300   ",
     "controller.cascade.inertia_estimate.rate",
     "[kg m^2/s, at most the tuning rules' whole J_l range (1.5 J_m) per loop period]"},
    // The rest of the one-sided ranges the loaders had.
    {"command amplitude beyond the drive", kOpenLoop, "amplitude: 60.0", "amplitude: 1e308",
     "controller.command.amplitude", "[rad/s, within the drive's max_speed"},
    {"command offset beyond the drive", kOpenLoop, "phase: 1.5707963",
     "phase: 1.5707963\n    offset: -1e308", "controller.command.offset",
     "[rad/s, within the drive's max_speed"},
    {"rotary torque command 1e308", kRotaryOpenLoop,
     "type: sine\n    amplitude: 8.0\n    frequency: 0.5", "type: constant\n    value: 1e308",
     "controller.command.value", "[N m, within the drive's max_torque"},
    {"patient torque beyond a person", kMarkov, "amplitude: 2.0", "amplitude: 1e308",
     "sim.patient_torque.amplitude", "in [0, 150] [N m, within a person's ankle torque"},
    {"external torque beyond the joint", kRotary, "external_torque:\n    type: zero",
     "external_torque:\n    type: constant\n    value: -1e9", "sim.external_torque.value",
     "in [-40, 40] [N m, within the URDF effort limit of joint"},
    {"trajectory amplitude beyond the ankle", kDefault, "amplitude: 0.2", "amplitude: 1e308",
     "controller.reference.trajectory.amplitude", "[rad, within the ankle's URDF limits"},
    {"markov period 1e308", kMarkov, "period: 0.5 ", "period: 1e308 ", "sim.mode_switching.period",
     "[s, from one sample time to 30 days]"},
    {"schedule time 1e308", kDefault, "times: [0.0, 5.0]", "times: [0.0, 1e308]",
     "sim.mode_switching.times[1]", "in [0, 2592000] [s, from 0 to 30 days]"},
    {"trapezoid dwell 1e308", kRotary, "dwell: 1.0 ", "dwell: 1e308 ",
     "controller.cascade.trajectory.dwell", "in [0, 2592000] [s, from 0 to 30 days]"},
    {"trapezoid start 1e308", kRotary, "start: 0.5 ", "start: 1e308 ",
     "controller.cascade.trajectory.start", "in [0, 2592000] [s"},
    {"trapezoid waypoint 1e308", kRotary, "waypoints: [0.0, 1.5708, 0.0]",
     "waypoints: [0.0, 1e308, 0.0]", "controller.cascade.trajectory.waypoints[1]",
     "[rad, within a turn]"},
    {"trapezoid velocity 1e308", kRotary, "max_velocity: 1.0 ", "max_velocity: 1e308 ",
     "controller.cascade.trajectory.max_velocity", "in (0, 1000] [rad/s]"},
    {"inertia estimate min acceleration 1e300", kRotary, "min_acceleration: 0.5",
     "min_acceleration: 1e300", "controller.cascade.inertia_estimate.min_acceleration",
     "[rad/s^2, at most drive.max_torque"},
    {"chirp sweep 1e308", kOpenLoop, "type: sine\n    amplitude: 60.0\n    frequency: 0.5",
     "type: chirp\n    amplitude: 60.0\n    f_start: 0.5\n    f_end: 2.0\n    sweep_time: 1e308",
     "controller.command.sweep_time", "[s, from one loop period to 30 days]"},
    {"chirp end frequency 1e308", kOpenLoop, "type: sine\n    amplitude: 60.0\n    frequency: 0.5",
     "type: chirp\n    amplitude: 60.0\n    f_start: 0.5\n    f_end: 1e308\n    sweep_time: 4",
     "controller.command.f_end", "in [0, 500) [Hz, below the Nyquist frequency"},
    // The watchdogs (supervisor.watchdogs): 'report' only on the paper's idealized drive, and
    // every number two-sided.
    {"watchdogs report on the rig drive", kDefault, "standstill_velocity: 1.0",
     "standstill_velocity: 1.0\n  watchdogs:\n    action: report", "supervisor.watchdogs.action",
     "'report' is for the paper's idealized drive only"},
    {"watchdogs report on the rotary joint", kRotary, "standstill_velocity: 1.0",
     "standstill_velocity: 1.0\n  watchdogs:\n    action: report", "supervisor.watchdogs.action",
     "'report' is for the paper's idealized drive only"},
    {"current RMS limit above the drive's current limit", kDefault, "standstill_velocity: 1.0",
     "standstill_velocity: 1.0\n  watchdogs:\n    current_rms_limit: 30",
     "supervisor.watchdogs.current_rms_limit", "A (up to the motor's current limit)"},
    {"oscillation cut-off at Nyquist", kDefault, "standstill_velocity: 1.0",
     "standstill_velocity: 1.0\n  watchdogs:\n    oscillation_cutoff: 500",
     "supervisor.watchdogs.oscillation_cutoff", "Hz (up to 0.9 of the loop's Nyquist)"},
    {"I2t limit at fold-back", kDefault, "standstill_velocity: 1.0",
     "standstill_velocity: 1.0\n  watchdogs:\n    i2t_limit: 1.0", "supervisor.watchdogs.i2t_limit",
     "[0.05, 0.99]"},
    {"tracking bound beyond the spring-force limit", kDefault, "standstill_velocity: 1.0",
     "standstill_velocity: 1.0\n  watchdogs:\n    tracking_bound: 1e6",
     "supervisor.watchdogs.tracking_bound", "N (up to the spring-force limit"},
    // The compliant stop (supervisor.compliant_stop): the SRPAR's only, every number two-sided.
    {"compliant stop on the rotary joint", kRotary, "standstill_velocity: 1.0",
     "standstill_velocity: 1.0\n  compliant_stop:\n    ramp_time: 0.5", "supervisor.compliant_stop",
     "the rotary joint's position cascade holds its payload"},
    {"compliant stop ramp of 1 ms", kDefault, "standstill_velocity: 1.0",
     "standstill_velocity: 1.0\n  compliant_stop:\n    ramp_time: 0.001",
     "supervisor.compliant_stop.ramp_time", "[0.05, 5]"},
    {"compliant stop ramp of a minute", kDefault, "standstill_velocity: 1.0",
     "standstill_velocity: 1.0\n  compliant_stop:\n    ramp_time: 60",
     "supervisor.compliant_stop.ramp_time", "[0.05, 5]"},
    {"compliant stop timeout within its ramp", kDefault, "standstill_velocity: 1.0",
     "standstill_velocity: 1.0\n  compliant_stop:\n    ramp_time: 1.0\n    timeout: 0.5",
     "supervisor.compliant_stop.timeout", "above compliant_stop.ramp_time and at most 30"},
    {"compliant stop timeout of an hour", kDefault, "standstill_velocity: 1.0",
     "standstill_velocity: 1.0\n  compliant_stop:\n    timeout: 3600",
     "supervisor.compliant_stop.timeout", "above compliant_stop.ramp_time and at most 30"},
    {"compliant stop rest force zero", kDefault, "standstill_velocity: 1.0",
     "standstill_velocity: 1.0\n  compliant_stop:\n    rest_force: 0",
     "supervisor.compliant_stop.rest_force", "at most half the spring-force limit"},
    {"compliant stop rest force beyond the limit", kDefault, "standstill_velocity: 1.0",
     "standstill_velocity: 1.0\n  compliant_stop:\n    rest_force: 1e4",
     "supervisor.compliant_stop.rest_force", "at most half the spring-force limit"},
    {"compliant stop unknown key", kDefault, "standstill_velocity: 1.0",
     "standstill_velocity: 1.0\n  compliant_stop:\n    ramp: 0.5", "supervisor.compliant_stop.ramp",
     "ramp_time, timeout, rest_force"},
    // The braking stop (supervisor.braking_stop): the rotary joint's only, two-sided.
    {"braking stop on the SRPAR", kDefault, "standstill_velocity: 1.0",
     "standstill_velocity: 1.0\n  braking_stop:\n    timeout: 2", "supervisor.braking_stop",
     "the SRPAR's controlled stop is the compliant stop"},
    {"braking stop timeout zero", kRotary, "    timeout: 2.0        #", "    timeout: 0 #",
     "supervisor.braking_stop.timeout", "above 0 and at most 30"},
    {"braking stop rest velocity zero", kRotary, "    rest_velocity: 0.05 #",
     "    rest_velocity: 0 #", "supervisor.braking_stop.rest_velocity",
     "at most half the URDF velocity limit"},
    {"braking stop rest velocity beyond the joint's speed", kRotary, "    rest_velocity: 0.05 #",
     "    rest_velocity: 100 #", "supervisor.braking_stop.rest_velocity",
     "at most half the URDF velocity limit"},
    {"braking stop deceleration beyond the drive's", kRotary, "    deceleration: 4.0   #",
     "    deceleration: 100 #", "supervisor.braking_stop.deceleration",
     "at most drive.max_torque / (J_m + J_l of the bare link)"},
    {"braking stop unknown key", kRotary, "    rest_velocity: 0.05 #",
     "    dwell: 2\n    rest_velocity: 0.05 #", "supervisor.braking_stop.dwell",
     "timeout, rest_velocity, deceleration"},
    // The emergency-stop input (sim.emergency_stop, epos.emergency_stop_input).
    {"emergency stop pressed after the run's end", kDefault, "  sensors:\n    quantize: true",
     "  emergency_stop:\n    press_at: 100\n  sensors:\n    quantize: true",
     "sim.emergency_stop.press_at", "within the run (loop.duration)"},
    {"emergency stop lost before the start", kRotary, "  sensors:\n    quantize: true",
     "  emergency_stop:\n    lost_at: -1\n  sensors:\n    quantize: true",
     "sim.emergency_stop.lost_at", "[s from the loop's start, within the run (loop.duration)]"},
    {"emergency stop unknown key", kDefault, "  sensors:\n    quantize: true",
     "  emergency_stop:\n    pressed: 1\n  sensors:\n    quantize: true",
     "sim.emergency_stop.pressed", "press_at, lost_at"},
    {"emergency stop input on an EPOS4's limit-switch bit", kEposVirtual, "bit: 16 ", "bit: 1 ",
     "epos.emergency_stop_input.bit", "a bit in [16, 31] of the EPOS4's 0x60FD"},
    {"emergency stop input beyond an EPOS2's 16 bits", kEposVirtual,
     "device: epos4                # epos4: CSV (mode 9), 0x3160:01; epos2: PVM (mode 3), "
     "0x207C:01\n  velocity_notation: -1",
     "device: epos2\n  velocity_notation: 0", "epos.emergency_stop_input.bit",
     "a bit in [0, 15] of the EPOS2's 0x2071:01"},
    {"emergency stop input bit 32", kEposVirtual, "bit: 16 ", "bit: 32 ",
     "epos.emergency_stop_input.bit", "an integer in [0, 31]"},
    {"emergency stop input without its bit", kEposVirtual, "bit: 16 ", "line: 16 ",
     "epos.emergency_stop_input.line", "bit"},
};

class RunFileRange : public ::testing::TestWithParam<OutOfRange> {};

TEST_P(RunFileRange, IsRefusedNamingFileKeyAndRange) {
  const OutOfRange& c = GetParam();
  test::ConfigSandbox box;
  box.replace(c.run, c.from, c.to);
  // A chirp has no phase: drop it where the case made the sine one.
  if (std::string(c.to).find("chirp") != std::string::npos) {
    box.replace(c.run, "\n    phase: 1.5707963", "");
  }
  try {
    load_run_config(box.path(c.run));
    FAIL() << c.name << ": loaded without an error";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_TRUE(e.file().ends_with(c.run)) << c.name << ": names file " << e.file();
    EXPECT_EQ(e.key_path(), c.key) << c.name << ": " << what;
    EXPECT_NE(what.find(c.run), std::string::npos) << what;
    EXPECT_NE(what.find(c.key), std::string::npos) << what;
    EXPECT_NE(what.find(c.says), std::string::npos) << c.name << ": " << what;
  }
}

INSTANTIATE_TEST_SUITE_P(Issue22, RunFileRange, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<OutOfRange>& p) {
                           std::string n = p.param.name;
                           for (char& c : n) {
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           }
                           return n;
                         });

TEST(RunFileSettings, TheEposMasterTakesTheSupervisorsStandstillVelocity) {
  // A quick stop during homing has come to rest below the same speed as the loop's.
  test::ConfigSandbox box;
  box.replace("srpar/run_epos_virtual.yaml", "standstill_velocity: 1.0",
              "standstill_velocity: 2.5");
  const RunConfig rc = load_run_config(box.path("srpar/run_epos_virtual.yaml"));
  EXPECT_EQ(rc.supervisor.standstill_velocity, 2.5);
  EXPECT_EQ(rc.epos.standstill_velocity, 2.5);
}

TEST(RunFileSettings, TheCompliantStopsKeysReachTheRunConfig) {
  test::ConfigSandbox box;
  box.replace(kDefault, "standstill_velocity: 1.0",
              "standstill_velocity: 1.0\n  compliant_stop:\n    ramp_time: 0.8\n    timeout: "
              "4.0\n    rest_force: 6.0");
  const RunConfig rc = load_run_config(box.path(kDefault));
  EXPECT_EQ(rc.supervisor.compliant_stop.ramp_time, 0.8);
  EXPECT_EQ(rc.supervisor.compliant_stop.timeout, 4.0);
  EXPECT_EQ(rc.supervisor.compliant_stop.rest_force, 6.0);
}

TEST(RunFileSettings, TheBrakingStopsKeysReachTheRunConfig) {
  test::ConfigSandbox box;
  box.replace(kRotary, "    timeout: 2.0        #", "    timeout: 1.5 #");
  box.replace(kRotary, "    rest_velocity: 0.05 #", "    rest_velocity: 0.02 #");
  box.replace(kRotary, "    deceleration: 4.0   #", "    deceleration: 6.0 #");
  const RunConfig rc = load_run_config(box.path(kRotary));
  EXPECT_EQ(rc.supervisor.braking_stop.timeout, 1.5);
  EXPECT_EQ(rc.supervisor.braking_stop.rest_velocity, 0.02);
  EXPECT_EQ(rc.supervisor.braking_stop.deceleration, 6.0);
  EXPECT_EQ(rc.controller.rotary.cascade.braking_deceleration, 6.0);
}

TEST(RunFileSettings, TheSimulatedSwitchOfAnEposRunNeedsTheDrivesInput) {
  // On backend epos the sim section is the virtual drive's plant: its switch reaches the master
  // only through the drive's input, so a sim.emergency_stop without epos.emergency_stop_input
  // would be pressed and never seen.
  test::ConfigSandbox box;
  box.replace(kEposVirtual, "  sensors:\n    quantize: true",
              "  emergency_stop:\n    press_at: 1\n  sensors:\n    quantize: true");
  const RunConfig rc = load_run_config(box.path(kEposVirtual));
  EXPECT_EQ(rc.epos.emergency_stop_bit, 16);
  EXPECT_TRUE(rc.sim.emergency_stop.wired);
  EXPECT_EQ(rc.sim.emergency_stop.press_at, 1.0);
  box.replace(kEposVirtual,
              "  emergency_stop_input:        # the operator's emergency stop, wired normally "
              "closed to a\n    bit: 16                    # drive input: its bit of 0x60FD, 1 "
              "while released (docs/safety.md)\n",
              "");
  try {
    load_run_config(box.path(kEposVirtual));
    FAIL() << "loaded without an error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key_path(), "sim.emergency_stop") << e.what();
    EXPECT_NE(std::string(e.what()).find("epos.emergency_stop_input as well"), std::string::npos)
        << e.what();
  }
}

TEST(RunFileSettings, AFileTelemetryLogIsRelativeToTheRunFile) {
  // As every path of a run file (issue 23: it was the working directory's, so a run started in
  // config/srpar logged into the configuration); an absolute path stays as it is.
  test::ConfigSandbox box;
  const RunConfig rc = load_run_config(box.path(kDefault));
  const std::filesystem::path dir = std::filesystem::absolute(box.path(kDefault)).parent_path();
  EXPECT_EQ(
      rc.telemetry.url,
      "file://" + (dir / "../../build/seactl_run.lcmlog").lexically_normal().string() + "?mode=w");
  box.replace(kDefault, "\"file://../../build/seactl_run.lcmlog?mode=w\"",
              "\"file:///tmp/seactl_abs.lcmlog?mode=w\"");
  EXPECT_EQ(load_run_config(box.path(kDefault)).telemetry.url,
            "file:///tmp/seactl_abs.lcmlog?mode=w");
}

}  // namespace
}  // namespace seactl::config
