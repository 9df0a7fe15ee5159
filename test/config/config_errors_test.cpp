// Every configuration mistake is an error that names the file, the key and what was expected,
// raised while loading: before anything moves.
#include <gtest/gtest.h>

#include <string>

#include "../support/config_sandbox.h"
#include "seactl/config/run_config.h"

namespace seactl::config {
namespace {

struct Mistake {
  const char* name;
  const char* file;  // file edited, relative to config/
  const char* from;  // text replaced
  const char* to;
  const char* run_file;    // run file loaded
  const char* error_file;  // the file the error must name (suffix)
  const char* key;         // the key path it must name
  const char* says;        // a phrase of the explanation
};

void PrintTo(const Mistake& m, std::ostream* os) { *os << m.name; }

class ConfigMistake : public ::testing::TestWithParam<Mistake> {};

TEST_P(ConfigMistake, IsANamedError) {
  const Mistake& m = GetParam();
  test::ConfigSandbox box;
  box.replace(m.file, m.from, m.to);
  try {
    load_run_config(box.path(m.run_file));
    FAIL() << m.name << ": loaded without an error";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_TRUE(e.file().ends_with(m.error_file)) << m.name << ": names file " << e.file();
    EXPECT_EQ(e.key_path(), m.key) << m.name << ": " << what;
    EXPECT_NE(what.find(m.says), std::string::npos) << m.name << ": " << what;
    // The message itself carries file and key, so a user sees both on one line.
    EXPECT_NE(what.find(m.error_file), std::string::npos) << what;
    if (*m.key) {
      EXPECT_NE(what.find(m.key), std::string::npos) << what;
    }
  }
}

constexpr const char* kSrparRun = "srpar/run_open_loop.yaml";
constexpr const char* kPlatform = "srpar/platform.yaml";
constexpr const char* kPatient = "srpar/patients/table1_subject.yaml";
constexpr const char* kSimPatient = "srpar/simulated/table1_subject.yaml";
constexpr const char* kRotaryRun = "fourbythree/run_default.yaml";
constexpr const char* kRotaryRx = "fourbythree/prescriptions/sec4_disk_change.yaml";
constexpr const char* kEposRun = "srpar/run_epos_virtual.yaml";

const Mistake kMistakes[] = {
    {"missing key", kPlatform,
     "  jacobian: 0.03              # J ~ l_1 [m/rad], Eq. 6 linearised for |phi_l| < 0.35 rad\n",
     "", kSrparRun, kPlatform, "transmission.jacobian", "missing"},
    {"negative inertia", kPlatform, "inertia: 0.0000138", "inertia: -0.0000138", kSrparRun,
     kPlatform, "motor.inertia", "expected a finite number in [1e-08, 0.01] [kg m^2]"},
    {"word for a number", kPlatform, "torque_constant: 0.0302", "torque_constant: lots", kSrparRun,
     kPlatform, "motor.torque_constant", "got 'lots'"},
    {"misspelt key", kPlatform, "  stiffness: 320000.0", "  stifness: 320000.0", kSrparRun,
     kPlatform, "spring.stifness", "unknown key"},
    {"sample time not 1 ms at 1 kHz", kPlatform, "sample_time: 0.001 ", "sample_time: 0.002 ",
     kSrparRun, kSrparRun, "loop.rate", "expected 500"},
    {"transition row does not sum to 1", kPatient, "  - [0.0,  0.9,  0.1]", "  - [0.0,  0.9,  0.2]",
     kSrparRun, kPatient, "transition_matrix", "row 2 sums to 1.1"},
    {"probability above 1", kPatient, "  - [0.95, 0.05, 0.0]", "  - [1.5, -0.5, 0.0]", kSrparRun,
     kPatient, "transition_matrix[0][0]", "expected a finite number in [0, 1]"},
    {"mode below the patient's lower limit", kPatient, "    inertia: 0.02\n",
     "    inertia: 0.00001\n", kSrparRun, kPatient, "modes.passive.inertia",
     "lower_limits.inertia"},
    {"thresholds out of order", kPatient, "resistive_max_velocity: 2.0",
     "resistive_max_velocity: 0.5", kSrparRun, kPatient, "mode_detector.resistive_max_velocity",
     "fixed_max_velocity"},
    {"cut-off beyond Eq. 38's range", kPatient, "cutoff_frequency: 0.1 ",
     "cutoff_frequency: 200.0 ", kSrparRun, kPatient, "mode_detector.cutoff_frequency",
     "2 pi f_c T_s < 1"},
    {"patient file missing", kSrparRun, "patients/table1_subject.yaml", "patients/nobody.yaml",
     kSrparRun, "patients/nobody.yaml", "", "cannot open"},
    {"unknown operation mode", kSrparRun, "modes: [passive]", "modes: [asleep]", kSrparRun,
     kSrparRun, "sim.mode_switching.modes[0]", "one of: fixed, resistive, passive"},
    {"two samples of delay", kSrparRun, "measurement_delay: 0 ", "measurement_delay: 2 ", kSrparRun,
     kSrparRun, "sim.sensors.measurement_delay", "an integer in [0, 1]"},
    {"URDF without the named joint", kPlatform, "ankle_joint: ankle", "ankle_joint: knee",
     kSrparRun, "urdf/srpar.urdf", "joint[@name='knee']", "no joint of that name"},
    {"URDF inertia contradicts Table 1", "urdf/srpar.urdf", "iyy=\"0.0013\"", "iyy=\"0.0026\"",
     kSrparRun, "urdf/srpar.urdf", "link[@name='foot_plate']/inertial", "expected 0.0013"},
    {"URDF link without inertia", "urdf/fourbythree_joint1.urdf",
     "    <inertial>\n      <origin xyz=\"0 0 0\" rpy=\"0 0 0\"/>\n      <mass value=\"1.0\"/>\n"
     "      <inertia ixx=\"0.650\" ixy=\"0\" ixz=\"0\" iyy=\"0.650\" iyz=\"0\" izz=\"0.650\"/>\n"
     "    </inertial>",
     "    <visual><geometry><box size=\"0.1 0.1 0.1\"/></geometry></visual>", kRotaryRun,
     "urdf/fourbythree_joint1.urdf", "link[@name='joint1_link']/inertial", "no inertia"},
    {"negative payload inertia", "fourbythree/payloads/disk_0.5kg.yaml", "axis_inertia: 0.09",
     "axis_inertia: -0.09", kRotaryRun, "fourbythree/payloads/disk_0.5kg.yaml", "axis_inertia",
     "in [0, 0.5] [kg m^2, at most mass x (1 m)^2]"},
    // The rotary joint's cascade (controller.cascade): the tuning rules' box, the URDF.
    {"payload beyond the tuning rules' box", "fourbythree/payloads/disk_2kg.yaml",
     "axis_inertia: 0.274", "axis_inertia: 1.5", kRotaryRun, kRotaryRx,
     "payload_schedule[0].payload", "outside the tuning rules' box [0.5, 2]"},
    {"run payload beyond the box", "fourbythree/payloads/disk_0.5kg.yaml",
     "mass: 0.5              # [kg]\naxis_inertia: 0.09", "mass: 5.0\naxis_inertia: 1.5",
     kRotaryRun, kRotaryRx, "payload", "J_l-hat = 2.434"},
    {"waypoint beyond the URDF", kRotaryRun, "waypoints: [0.0, 1.5708, 0.0]",
     "waypoints: [0.0, 2.5, 0.0]", kRotaryRun, kRotaryRun,
     "controller.cascade.trajectory.waypoints[1]", "within the URDF limits [-2.000000, 2.000000]"},
    {"trapezoid faster than the URDF", kRotaryRun, "max_velocity: 1.0 ", "max_velocity: 4.0 ",
     kRotaryRun, kRotaryRun, "controller.cascade.trajectory.max_velocity",
     "URDF velocity limit 3.000000"},
    {"no table for w_dv", kRotaryRun, "velocity_crossover: 3 ", "velocity_crossover: 11 ",
     kRotaryRun, kRotaryRun, "controller.cascade.velocity_crossover", "an integer in [3, 10]"},
    {"unknown gain schedule", kRotaryRun, "gains: scheduled ", "gains: adaptive ", kRotaryRun,
     kRotaryRun, "controller.cascade.gains", "scheduled, frozen"},
    {"payload change after the run", kRotaryRx, "time: 3.0,", "time: 9.0,", kRotaryRun, kRotaryRx,
     "payload_schedule[0].time", "within the run's duration"},
    {"payload changes out of order", kRotaryRx,
     "  - {time: 3.0, payload: ../payloads/disk_2kg.yaml}",
     "  - {time: 3.0, payload: ../payloads/disk_2kg.yaml}\n"
     "  - {time: 2.0, payload: ../payloads/disk_1kg.yaml}",
     kRotaryRun, kRotaryRx, "payload_schedule[1].time", "times strictly increasing"},
    // The task's prescription (fourbythree/prescriptions/): inside the URDF, against the run.
    {"payload schedule in the run file", kRotaryRun, "    inertia_estimate:",
     "    payload_schedule:\n      - {time: 3.0, payload: payloads/disk_2kg.yaml}\n"
     "    inertia_estimate:",
     kRotaryRun, kRotaryRun, "controller.cascade.payload_schedule", "its prescription's"},
    {"payload in the run file", kRotaryRun, "joint: joint1.yaml",
     "joint: joint1.yaml\npayload: payloads/disk_0.5kg.yaml", kRotaryRun, kRotaryRun, "payload",
     "the payloads a task mounts are its prescription's"},
    {"range of motion beyond the URDF", kRotaryRx, "  upper: 1.66", "  upper: 2.5", kRotaryRun,
     kRotaryRx, "range_of_motion.upper", "below the device's, the URDF upper limit 2 rad"},
    {"range of motion inverted", kRotaryRx, "  lower: -0.25", "  lower: 1.75", kRotaryRun,
     kRotaryRx, "range_of_motion.upper", "an upper edge above the lower one"},
    {"spring torque at the URDF effort", kRotaryRx, "max_spring_torque: 20.0",
     "max_spring_torque: 40.0", kRotaryRun, kRotaryRx, "max_spring_torque",
     "a torque below the device's, the URDF effort 40 N m"},
    {"link speed at the URDF velocity", kRotaryRx, "max_link_speed: 1.3", "max_link_speed: 3.0",
     kRotaryRun, kRotaryRx, "max_link_speed", "a speed below the device's, the URDF velocity 3"},
    {"prescription for another joint", kRotaryRx, "joint: fourbythree_joint1",
     "joint: fourbythree_joint2", kRotaryRun, kRotaryRx, "joint",
     "the run's joint 'fourbythree_joint1'"},
    {"trapezoid outside the range of motion", kRotaryRx, "  upper: 1.66", "  upper: 1.5",
     kRotaryRun, kRotaryRun, "controller.cascade.trajectory.waypoints[1]",
     "within the prescription's range of motion"},
    {"trapezoid faster than prescribed", kRotaryRx, "max_link_speed: 1.3", "max_link_speed: 0.9",
     kRotaryRun, kRotaryRun, "controller.cascade.trajectory.max_velocity",
     "below the prescription's max_link_speed"},
    {"no room to brake before the URDF", kRotaryRun, "    deceleration: 4.0   #",
     "    deceleration: 2.0   #", kRotaryRun, kRotaryRx, "range_of_motion",
     "the link needs pi v^2 / (4 a) = 0.663661 rad, the range leaves 0.340000 rad"},
    {"payload changes with open loop", "fourbythree/prescriptions/disk_0.5kg.yaml",
     "payload: ../payloads/disk_0.5kg.yaml",
     "payload: ../payloads/disk_0.5kg.yaml\npayload_schedule:\n  - {time: 1.0, payload: "
     "../payloads/disk_2kg.yaml}",
     "fourbythree/run_open_loop.yaml", "fourbythree/prescriptions/disk_0.5kg.yaml",
     "payload_schedule", "no payload changes with controller.type open_loop"},
    {"inertia estimate with a zero memory", kRotaryRun, "memory: 0.5 ", "memory: 0.0 ", kRotaryRun,
     kRotaryRun, "controller.cascade.inertia_estimate.memory", "[0.01, 100] [s]"},
    {"SRPAR law on the rotary joint", kRotaryRun, "type: cascade", "type: rrdmjls", kRotaryRun,
     kRotaryRun, "controller.type", "open_loop, cascade"},
    {"not YAML", kPlatform, "name: srpar", "name: [srpar", kSrparRun, kPlatform, "",
     "not valid YAML"},
    {"Markov period off the sample grid", "srpar/run_markov.yaml", "period: 0.5 ",
     "period: 0.0015 ", "srpar/run_markov.yaml", "srpar/run_markov.yaml",
     "sim.mode_switching.period", "whole number of sample times"},
    {"chirp without its sweep time", kSrparRun,
     "    type: sine\n    amplitude: 60.0\n    frequency: 0.5\n    phase: 1.5707963",
     "    type: chirp\n    amplitude: 60.0\n    f_start: 0.1\n    f_end: 5.0", kSrparRun, kSrparRun,
     "controller.command.sweep_time", "missing"},
    // Files the loop could not run are refused at load, naming the file and the entry, so that
    // check-config and run agree.
    {"gain row without integral action", "srpar/gains_rrdmjls.yaml", "79.393173198482941", "0.0",
     "srpar/run_paper.yaml", "srpar/gains_rrdmjls.yaml", "gains.passive[4]", "non-zero K_int"},
    {"filter with a negative low-frequency gain", "srpar/hinf_synthesized_1khz.yaml",
     "c: [-0.00017571458839887191]\nd: 0.62138681242899996",
     "c: [0.00017571458839887191]\nd: -0.62138681242899996", "srpar/run_hinf.yaml",
     "srpar/hinf_synthesized_1khz.yaml", "", "low-frequency gain must be positive"},
    {"commands accepted over the network", kSrparRun, "accept_commands: false",
     "accept_commands: true", kSrparRun, kSrparRun, "telemetry.accept_commands",
     "must not move because a network message said so"},
    {"trajectory beyond the URDF ankle range", "srpar/run_default.yaml", "      amplitude: 0.2",
     "      amplitude: 0.5", "srpar/run_default.yaml", "srpar/run_default.yaml",
     "controller.reference.trajectory.amplitude", "within the ankle's URDF limits"},
    {"open-loop velocity beyond the drive", kSrparRun, "    amplitude: 60.0",
     "    amplitude: 600.0", kSrparRun, kSrparRun, "controller.command.amplitude",
     "within the drive's max_speed"},
    {"open-loop torque beyond the drive", "fourbythree/run_open_loop.yaml", "    amplitude: 8.0",
     "    amplitude: 80.0", "fourbythree/run_open_loop.yaml", "fourbythree/run_open_loop.yaml",
     "controller.command.amplitude", "within the drive's max_torque"},
    {"force reference beyond the spring-force limit", "srpar/run_default.yaml",
     "    type: impedance\n    trajectory:             # desired ankle angle [rad]\n      type: "
     "sine\n      amplitude: 0.2\n      frequency: 0.25",
     "    type: force\n    force:\n      type: constant\n      value: 2000.0",
     "srpar/run_default.yaml", "srpar/run_default.yaml", "controller.reference.force.value",
     "within the spring-force limit"},
    {"drive torque above the URDF effort", "fourbythree/joint1.yaml", "max_torque: 40.0",
     "max_torque: 60.0", kRotaryRun, "fourbythree/joint1.yaml", "drive.max_torque",
     "at most the URDF effort limit"},
    {"a key given twice", kPlatform, "  pulley_ratio: 2.0",
     "  pulley_ratio: 2.0\n  pulley_ratio: 3.0", kSrparRun, kPlatform, "transmission.pulley_ratio",
     "given twice"},
    {"two YAML documents in one file", kPatient, "name: table1_subject",
     "name: table1_subject\n---\nname: someone_else", kSrparRun, kPatient, "",
     "expected one YAML document"},
    // Integrity: a gain table or a filter is what its design command wrote, or it is refused.
    {"negated integral gain", "srpar/gains_rrdmjls.yaml", "75.008431703204039",
     "-75.008431703204039", "srpar/run_paper.yaml", "srpar/gains_rrdmjls.yaml", "content_hash",
     "edited after `seactl design rrdmjls` wrote it"},
    {"absurd gain", "srpar/gains_rrdmjls.yaml", "-11.146711635750421", "1e308",
     "srpar/run_paper.yaml", "srpar/gains_rrdmjls.yaml", "content_hash", "edited after"},
    {"a gain row under an unknown mode", "srpar/gains_rrdmjls.yaml", "  resistive: [",
     "  passive_x: [", "srpar/run_paper.yaml", "srpar/gains_rrdmjls.yaml", "gains.passive_x",
     "unknown key"},
    {"the paper's reading claimed", "srpar/gains_rrdmjls.yaml", "reading: velocity_source",
     "reading: paper_eq27", "srpar/run_paper.yaml", "srpar/gains_rrdmjls.yaml", "content_hash",
     "edited after"},
    // The rig design's table: its rows, its Kalman gains and its delay are under the digest too.
    {"rig table: a gain edited", "srpar/gains_rrdmjls_rig.yaml", "-1.1703267311713257",
     "-11.703267311713257", "srpar/run_default.yaml", "srpar/gains_rrdmjls_rig.yaml",
     "content_hash", "edited after"},
    {"rig table: delay claimed shorter", "srpar/gains_rrdmjls_rig.yaml", "delay: 3", "delay: 2",
     "srpar/run_default.yaml", "srpar/gains_rrdmjls_rig.yaml", "modes.fixed.k", "5 numbers"},
    {"rig table: a Kalman gain edited", "srpar/gains_rrdmjls_rig.yaml",
     "0.0018296598707788871, -4.4506029332046939]   # column-major\n  resistive:",
     "0.0018296598707788871, -44.506029332046939]   # column-major\n  resistive:",
     "srpar/run_default.yaml", "srpar/gains_rrdmjls_rig.yaml", "content_hash", "edited after"},
    {"rig table: structure unknown", "srpar/gains_rrdmjls_rig.yaml", "structure: rig",
     "structure: rig2", "srpar/run_default.yaml", "srpar/gains_rrdmjls_rig.yaml", "structure",
     "rig"},
    {"filter coefficient edited", "srpar/hinf_synthesized_1khz.yaml", "d: 0.62138681242899996",
     "d: 0.7", "srpar/run_hinf.yaml", "srpar/hinf_synthesized_1khz.yaml", "content_hash",
     "edited after `seactl design hinf --c2d` wrote it"},
    {"filter source hash edited", "srpar/hinf_synthesized_1khz.yaml",
     "source_hash: \"fnv1a64:92cbf08b487c1a69\"", "source_hash: x", "srpar/run_hinf.yaml",
     "srpar/hinf_synthesized_1khz.yaml", "content_hash", "edited after"},
    // backend: epos (issue 11): the epos section is typed at load.
    {"epos bus without its transport", kEposRun, "bus: unix:/tmp/seactl_can0.sock", "bus: can0",
     kEposRun, kEposRun, "epos.bus", "expected 'unix:PATH' (a seactl canhub) or 'socketcan:IFACE'"},
    {"epos node-ID out of range", kEposRun, "node_id: 1 ", "node_id: 128 ", kEposRun, kEposRun,
     "epos.node_id", "an integer in [1, 127]"},
    {"epos device unknown", kEposRun, "device: epos4", "device: epos3", kEposRun, kEposRun,
     "epos.device", "epos4"},
    {"epos master node-ID is the drive's", kEposRun, "master_node_id: 127", "master_node_id: 1",
     kEposRun, kEposRun, "epos.master_node_id", "other than the drive's node_id"},
    {"epos heartbeat consumer not above the producer", kEposRun, "drive_heartbeat_consumer_ms: 50",
     "drive_heartbeat_consumer_ms: 10", kEposRun, kEposRun, "epos.drive_heartbeat_consumer_ms",
     "above heartbeat_producer_ms"},
    {"epos velocity notation on an EPOS2", kEposRun, "device: epos4", "device: epos2", kEposRun,
     kEposRun, "epos.velocity_notation", "0 for an EPOS2"},
    {"backend epos without its section", "srpar/run_default.yaml", "backend: sim", "backend: epos",
     "srpar/run_default.yaml", "srpar/run_default.yaml", "epos", "missing"},
    {"epos section with backend sim", kEposRun, "backend: epos", "backend: sim", kEposRun, kEposRun,
     "epos", "needs backend: epos"},
    {"backend epos on the rotary joint without its section", kRotaryRun, "backend: sim",
     "backend: epos", kRotaryRun, kRotaryRun, "epos", "missing"},
    {"the rotary joint's CST on an EPOS2", "fourbythree/run_epos_virtual.yaml",
     "device: epos4                # CST (mode 10) is an EPOS4 mode\n  velocity_notation: -1",
     "device: epos2\n  velocity_notation: 0", "fourbythree/run_epos_virtual.yaml",
     "fourbythree/run_epos_virtual.yaml", "epos.device", "epos4 for the rotary joint"},
    {"homing on the rotary joint's torque drive", "fourbythree/run_epos_virtual.yaml",
     "device: epos4                # CST (mode 10) is an EPOS4 mode",
     "device: epos4\n  homing:\n    method: actual_position", "fourbythree/run_epos_virtual.yaml",
     "fourbythree/run_epos_virtual.yaml", "epos.homing", "is the SRPAR's"},
    {"a power-cycle restart on the rotary joint", "fourbythree/run_epos_virtual.yaml",
     "device: epos4                # CST (mode 10) is an EPOS4 mode",
     "device: epos4\n  restart_after_power_cycle:\n    max_restarts: 1",
     "fourbythree/run_epos_virtual.yaml", "fourbythree/run_epos_virtual.yaml",
     "epos.restart_after_power_cycle", "not restarted after a power cycle"},
    {"a joint torque 0x6071 cannot carry", "fourbythree/joint1.yaml", "gear_ratio: 100.0",
     "gear_ratio: 1.0", kRotaryRun, "fourbythree/joint1.yaml", "drive.max_torque",
     "at most 32,767 per mille of gear_ratio x motor_rated_torque"},
    // The simulated patient's voluntary torque (its own file, the simulator's) and the impedance
    // detector: every key bounded on both sides, named with file and key.
    {"voluntary torque beyond a person's", kSimPatient, "    amplitude: 1.0\n",
     "    amplitude: 400.0\n", kSrparRun, kSimPatient, "voluntary_torque.resistive.amplitude",
     "in [0, 150] [N m]"},
    {"voluntary torque too fast", kSimPatient, "    frequency: 0.05", "    frequency: 30.0",
     kSrparRun, kSimPatient, "voluntary_torque.resistive.frequency", "(0, 3]"},
    {"voluntary torque with a negative amplitude", kSimPatient, "    amplitude: 1.0\n",
     "    amplitude: -1.0\n", kSrparRun, kSimPatient, "voluntary_torque.resistive.amplitude",
     "in [0, 150]"},
    {"activation lag of seconds", kSimPatient, "activation_time_constant: 0.05",
     "activation_time_constant: 5.0", kSrparRun, kSimPatient,
     "voluntary_torque.activation_time_constant", "in [0, 1] [s]"},
    {"voluntary torque for an unknown mode", kSimPatient, "  passive:      # limp",
     "  floppy:      # limp", kSrparRun, kSimPatient, "voluntary_torque.floppy", "unknown key"},
    {"a simulated push faster than the patient's push_rate", kSimPatient, "    amplitude: 1.0\n",
     "    amplitude: 3.0\n", kSrparRun, kSimPatient, "voluntary_torque.resistive",
     "no faster than the patient file's push_rate.resistive (0.314159 N m/s, the estimator's "
     "bound), got one changing at up to 0.942478 N m/s"},
    {"a simulated patient of another patient", kSimPatient, "patient: table1_subject ",
     "patient: second_subject ", kSrparRun, kSimPatient, "patient",
     "the run's patient 'table1_subject', got 'second_subject'"},
    {"no simulated patient", kSrparRun, "  simulated_patient: simulated/table1_subject.yaml", "",
     kSrparRun, kSrparRun, "sim.simulated_patient", "missing (required)"},
    {"a patient file without its push rate", kPatient, "  resistive: 0.3141592654",
     "  resistivee: 0.3141592654", kSrparRun, kPatient, "push_rate.resistivee", "unknown key"},
    {"unknown detector", "srpar/run_default.yaml", "detector: impedance", "detector: psychic",
     "srpar/run_default.yaml", "srpar/run_default.yaml", "controller.mode.detector", "psychic"},
    {"estimator memory below 10 samples", "srpar/run_default.yaml", "    initial: resistive\n",
     "    initial: resistive\n    estimator:\n      memory: 0.001\n", "srpar/run_default.yaml",
     "srpar/run_default.yaml", "controller.mode.estimator.memory", "in [0.01, 10] [s]"},
    {"estimator memory of minutes", "srpar/run_default.yaml", "    initial: resistive\n",
     "    initial: resistive\n    estimator:\n      memory: 60\n", "srpar/run_default.yaml",
     "srpar/run_default.yaml", "controller.mode.estimator.memory", "in [0.01, 10] [s]"},
    {"excitation below the sensor floor", "srpar/run_default.yaml", "    initial: resistive\n",
     "    initial: resistive\n    estimator:\n      excitation_angle: 1.0e-5\n",
     "srpar/run_default.yaml", "srpar/run_default.yaml",
     "controller.mode.estimator.excitation_angle", "above angle_noise"},
    {"estimator filter beyond its discretization", "srpar/run_default.yaml",
     "    initial: resistive\n",
     "    initial: resistive\n    estimator:\n      filter_cutoff: 100\n", "srpar/run_default.yaml",
     "srpar/run_default.yaml", "controller.mode.estimator.filter_cutoff", "2 pi f T_s <= 0.2"},
    {"misspelt estimator key", "srpar/run_default.yaml", "    initial: resistive\n",
     "    initial: resistive\n    estimator:\n      memroy: 0.1\n", "srpar/run_default.yaml",
     "srpar/run_default.yaml", "controller.mode.estimator.memroy", "unknown key"},
    {"min_fit of 1", "srpar/run_default.yaml", "    initial: resistive\n",
     "    initial: resistive\n    estimator:\n      min_fit: 1.0\n", "srpar/run_default.yaml",
     "srpar/run_default.yaml", "controller.mode.estimator.min_fit", "in (0, 1)"},
    {"negative evidence gate", "srpar/run_default.yaml", "    initial: resistive\n",
     "    initial: resistive\n    estimator:\n      evidence_gate: -1\n", "srpar/run_default.yaml",
     "srpar/run_default.yaml", "controller.mode.estimator.evidence_gate", "in [0, 100]"},
    {"negative patient torque rate", "srpar/run_default.yaml", "    initial: resistive\n",
     "    initial: resistive\n    estimator:\n      patient_torque_rate:\n        resistive: -1\n",
     "srpar/run_default.yaml", "srpar/run_default.yaml",
     "controller.mode.estimator.patient_torque_rate.resistive", "in [0, 10000] [N m/s]"},
    {"patient torque rate for the fixed mode", "srpar/run_default.yaml", "    initial: resistive\n",
     "    initial: resistive\n    estimator:\n      patient_torque_rate:\n        fixed: 1\n",
     "srpar/run_default.yaml", "srpar/run_default.yaml",
     "controller.mode.estimator.patient_torque_rate.fixed", "unknown key"},
    {"stiffness tolerance of 0", "srpar/run_default.yaml", "    initial: resistive\n",
     "    initial: resistive\n    estimator:\n      stiffness_tolerance: 0\n",
     "srpar/run_default.yaml", "srpar/run_default.yaml",
     "controller.mode.estimator.stiffness_tolerance", "in (0, 1]"},
    {"voluntary steps with no activation lag", kSimPatient,
     "activation_time_constant: 0.05   # [s] muscles take 10-100 ms to (de)activate: no steps\n"
     "  fixed:        # mid-stance, foot loaded: part of the body weight on the plate, ankle "
     "locked\n    type: constant\n    value: 5.0\n  resistive:    # holds against the platform "
     "and pushes, slowly (one push in 20 s)\n    type: sine\n    amplitude: 1.0\n    frequency: "
     "0.05",
     "activation_time_constant: 0.0\n  fixed:\n    type: constant\n    value: 5.0\n"
     "  resistive:\n    type: steps\n    times: [1.0]\n    values: [2.0]",
     kSrparRun, kSimPatient, "voluntary_torque.resistive",
     "infinite N m/s (steps with no activation_time_constant)"},
};

INSTANTIATE_TEST_SUITE_P(Mistakes, ConfigMistake, ::testing::ValuesIn(kMistakes),
                         [](const ::testing::TestParamInfo<Mistake>& p) {
                           std::string n = p.param.name;
                           for (char& c : n) {
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           }
                           return n;
                         });

TEST(Integrity, SwappedGainRowsAreRefused) {
  // The rows of the resistive and the passive mode exchanged, keys kept.
  test::ConfigSandbox box;
  const std::string t = box.read("srpar/gains_rrdmjls.yaml");
  const auto line = [&](const std::string& key) {
    const std::size_t b = t.find("  " + key + ": [");
    return t.substr(b, t.find('\n', b) - b);
  };
  const std::string r = line("resistive"), p = line("passive");
  std::string swapped = t;
  swapped.replace(swapped.find(r), r.size(), "  resistive: " + p.substr(p.find('[')));
  swapped.replace(swapped.find(p), p.size(), "  passive: " + r.substr(r.find('[')));
  ASSERT_NE(swapped, t);
  box.write("srpar/gains_rrdmjls.yaml", swapped);
  try {
    load_run_config(box.path("srpar/run_paper.yaml"));
    FAIL() << "a table with swapped rows loaded";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key_path(), "content_hash") << e.what();
  }
}

TEST(Integrity, AFilterWhoseSourceChangedIsRefused) {
  // The continuous controller redesigned (its output limit here) without discretizing again.
  test::ConfigSandbox box;
  box.replace("srpar/hinf_synthesized.yaml", "output_limit: 523.6", "output_limit: 400.0");
  try {
    load_run_config(box.path("srpar/run_hinf.yaml"));
    FAIL() << "a filter whose source changed loaded";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key_path(), "source_hash") << e.what();
    EXPECT_NE(std::string(e.what()).find("is not the one this filter was made from"),
              std::string::npos)
        << e.what();
  }
}

TEST(ConfigDefaults, ShippedRunFilesLoad) {
  for (const char* f :
       {"srpar/run_default.yaml", "srpar/run_open_loop.yaml", "srpar/run_markov.yaml",
        "fourbythree/run_default.yaml", "fourbythree/run_open_loop.yaml",
        "srpar/run_epos_virtual.yaml", "srpar/run_epos_rig.yaml"}) {
    EXPECT_NO_THROW(load_run_config(std::string(SEACTL_CONFIG_DIR) + "/" + f)) << f;
  }
}

TEST(ConfigDefaults, Table1IsLoadedAsPrinted) {
  const RunConfig rc =
      load_run_config(std::string(SEACTL_CONFIG_DIR) + "/srpar/run_open_loop.yaml");
  ASSERT_TRUE(rc.srpar);
  const SrparPlatform& p = rc.srpar->platform;
  EXPECT_DOUBLE_EQ(p.spring_stiffness, 320000.0);
  EXPECT_DOUBLE_EQ(p.drive.kp, 30.42);
  // Eq. 2 by hand: rho = 2 pi / 0.0025, M_meq = rho^2 (5.5e-5 + 4 * 1.38e-5).
  const double rho = 2.0 * 3.14159265358979323846 / 0.0025;
  EXPECT_NEAR(p.m_meq(), rho * rho * (0.000055 + 4 * 0.0000138), 1e-9);
  EXPECT_NEAR(p.m_meq(), 696.08, 0.01);
  EXPECT_NEAR(p.b_meq(), rho * rho * 4 * 0.00287, 1e-6);
  const Patient& pt = rc.srpar->patient;
  EXPECT_DOUBLE_EQ(pt.mode(OperationMode::kFixed).stiffness, 4e5);
  EXPECT_DOUBLE_EQ(pt.mode(OperationMode::kPassive).damping, 0.5);
  EXPECT_DOUBLE_EQ(pt.transition_matrix(2, 1), 0.1);
  EXPECT_DOUBLE_EQ(rc.srpar->ankle.upper, 0.35);
  EXPECT_DOUBLE_EQ(rc.srpar->ankle.lower, -0.35);
}

TEST(ConfigDefaults, PayloadAddsToTheUrdfLinkInertia) {
  // Table 11: J_l with the 0.5 kg disk is 0.740 kg m^2, of which 0.650 is the link (URDF).
  const RunConfig rc =
      load_run_config(std::string(SEACTL_CONFIG_DIR) + "/fourbythree/run_default.yaml");
  ASSERT_TRUE(rc.rotary);
  EXPECT_NEAR(rc.rotary->urdf_joint.child_axis_inertia, 0.650, 1e-12);
  EXPECT_NEAR(rc.rotary->link_inertia, 0.740, 1e-12);
  // Reduced values of Table 10: J_l^ = J_l / J_m, h^ = h / sqrt(k J_m).
  const RotaryJoint& j = rc.rotary->joint;
  EXPECT_NEAR(0.650 / j.motor_inertia, 0.736, 5e-4);
  EXPECT_NEAR(j.spring_damping / std::sqrt(j.spring_stiffness * j.motor_inertia), 0.3097, 5e-5);
  EXPECT_NEAR(j.motor_viscous / std::sqrt(j.spring_stiffness * j.motor_inertia), 0.2734, 5e-5);
}

// Issue 24: the voluntary torque's step times are strictly increasing: increasing times load, a
// repeated or an earlier one is refused naming the entry (a check with the comparison turned
// the wrong way round refuses every profile of more than one step, and no shipped patient has
// one).
TEST(SimulatedPatientFile, VoluntaryTorqueStepsLoadWhenTheirTimesIncreaseAndAreRefusedOtherwise) {
  const std::string fixed =
      "  fixed:        # mid-stance, foot loaded: part of the body weight on the plate, ankle "
      "locked\n    type: constant\n    value: 5.0\n";
  const auto load_with_steps = [&fixed](const std::string& times) {
    test::ConfigSandbox box;
    box.replace(
        kSimPatient, fixed,
        "  fixed:\n    type: steps\n    times: " + times + "\n    values: [2.0, -3.0, 0.0]\n");
    (void)load_run_config(box.path("srpar/run_default.yaml"));
  };
  EXPECT_NO_THROW(load_with_steps("[1.0, 2.0, 4.0]"));
  for (const std::string bad : {"[1.0, 1.0, 4.0]", "[1.0, 3.0, 2.0]"}) {
    try {
      load_with_steps(bad);
      ADD_FAILURE() << bad << ": loaded";
    } catch (const ConfigError& e) {
      EXPECT_TRUE(e.file().ends_with(kSimPatient)) << e.file();
      EXPECT_NE(std::string(e.what()).find("times strictly increasing"), std::string::npos)
          << e.what();
    }
  }
}

}  // namespace
}  // namespace seactl::config
