#include "seactl/config/patient.h"

#include <cmath>
#include <numbers>

namespace seactl::config {
namespace {

// Two-sided ranges of a human ankle as Eq. 4 models it (J_h, C_h, K_h about the ankle axis).
// J_h: the most a person can present is the whole standing body pivoting about the ankle, an
// inverted pendulum of ~80 kg at ~1 m, ~80 kg m^2; Table 1's fixed mode (50 kg m^2) models just
// that. 100 kg m^2 bounds it.
constexpr double kMaxAnkleInertia = 100.0;
// C_h and K_h: a living ankle measures 0.1 .. 10 N m s/rad and up to ~1e3 N m/rad at full
// co-contraction; Table 1's fixed mode (1e5, 4e5) is a modelling device for "Z_l -> infinity":
// 4e5 N m/rad is ~1,400 times the spring as the ankle sees it (K_s J^2 = 288 N m/rad), so the
// spring takes all the motion. Beyond 1e6 nothing changes physically; the design model only
// loses conditioning. 1e6 bounds both.
constexpr double kMaxAnkleDamping = 1e6;
constexpr double kMaxAnkleStiffness = 1e6;

AnkleImpedance parse_impedance(const Node& n, bool allow_zero_inertia) {
  n.expect_keys({"inertia", "damping", "stiffness"});
  AnkleImpedance a;
  a.inertia =
      n.number("inertia", allow_zero_inertia ? Range::closed(0.0, kMaxAnkleInertia, "kg m^2")
                                             : Range::positive_up_to(kMaxAnkleInertia, "kg m^2"));
  a.damping = n.number("damping", Range::closed(0.0, kMaxAnkleDamping, "N m s/rad"));
  // A living ankle is 1 N m/rad or stiffer (Table 1: 20 passive, 200 resistive); a value
  // between 0 and 1 is most likely N m/deg.
  a.stiffness = n.number("stiffness", Range::closed(0.0, kMaxAnkleStiffness, "N m/rad"),
                         Plausible{1.0, kMaxAnkleStiffness, true,
                                   "an ankle's stiffness is 0 or 1 to 1e6 N m/rad; N m/deg?"});
  return a;
}

// A person's voluntary ankle torque: a healthy adult's maximal plantarflexion is about 150 N m,
// and voluntary torque modulation does not reach beyond a few hertz.
constexpr double kMaxVoluntaryTorque = 150.0;   // [N m]
constexpr double kMaxVoluntaryFrequency = 3.0;  // [Hz]
// The fastest voluntary torque change: the whole 150 N m within a muscle's fastest activation
// (~10 ms) is 15,000 N m/s; 1e4 bounds it.
constexpr double kMaxPushRate = 1e4;  // [N m/s]

}  // namespace

SignalProfile parse_voluntary_torque(const Node& n) {
  using T = SignalProfile::Type;
  SignalProfile s;
  s.type = n.choice<T>(
      "type",
      {{"zero", T::kZero}, {"constant", T::kConstant}, {"sine", T::kSine}, {"steps", T::kSteps}});
  const Range torque = Range::closed(-kMaxVoluntaryTorque, kMaxVoluntaryTorque, "N m");
  if (s.type == T::kZero) {
    n.expect_keys({"type"});
  } else if (s.type == T::kConstant) {
    n.expect_keys({"type", "value"});
    s.offset = n.number("value", torque);
  } else if (s.type == T::kSine) {
    n.expect_keys({"type", "amplitude", "frequency", "offset", "phase"});
    s.amplitude = n.number("amplitude", Range::closed(0.0, kMaxVoluntaryTorque, "N m"));
    s.frequency = n.number("frequency",
                           Range{0.0, kMaxVoluntaryFrequency, false, true, "Hz, a voluntary rate"});
    s.offset = n.number_or("offset", 0.0, torque);
    s.phase = n.number_or("phase", 0.0,
                          Range::closed(-2.0 * std::numbers::pi, 2.0 * std::numbers::pi, "rad"));
  } else {
    n.expect_keys({"type", "times", "values"});
    const auto times = n.numbers("times", 0, Range::closed(0.0, 3600.0, "s since the mode began"));
    const auto values = n.numbers("values", times.size(), torque);
    if (times.empty() || times.size() > SignalProfile::kMaxSteps) {
      n.at("times").fail_expected("1 to " + std::to_string(SignalProfile::kMaxSteps) + " steps");
    }
    for (std::size_t i = 0; i < times.size(); ++i) {
      if (i > 0 && !(times[i] > times[i - 1]))
        n.at("times")[i].fail_expected("times strictly increasing");
      s.step_times[i] = times[i];
      s.step_values[i] = values[i];
    }
    s.num_steps = times.size();
  }
  if (s.max_abs() > kMaxVoluntaryTorque) {
    n.fail_expected("a voluntary torque within +-" + std::to_string(kMaxVoluntaryTorque) +
                    " N m (offset + amplitude)");
  }
  return s;
}

void validate_transition_matrix(const Node& node, const Eigen::MatrixXd& p) {
  for (Eigen::Index r = 0; r < p.rows(); ++r) {
    const double sum = p.row(r).sum();
    if (std::abs(sum - 1.0) > 1e-9) {
      node.fail("row " + std::to_string(r + 1) + " sums to " + std::to_string(sum) +
                ", expected every row of a transition matrix to sum to 1");
    }
  }
}

PatientFile parse_patient(const Node& root, double sample_time) {
  // The impedance law's K_v, B_v are a therapist's: the prescription's (prescription.h).
  // The simulated patient's own torque is the simulator's (the run file's sim.voluntary_torque);
  // how fast this person can push (push_rate) is theirs.
  root.expect_keys(
      {"name", "modes", "lower_limits", "transition_matrix", "push_rate", "mode_detector"});
  PatientFile file;
  Patient& p = file.patient;
  p.name = root.string("name");

  const Node modes = root.at("modes");
  modes.expect_keys({"fixed", "resistive", "passive"});
  const Node limits_node = root.at("lower_limits");
  p.lower_limits = parse_impedance(limits_node, true);
  for (OperationMode m : kAllOperationModes) {
    const Node mn = modes.at(mode_name(m));
    const AnkleImpedance a = parse_impedance(mn, false);
    if (a.inertia < p.lower_limits.inertia) {
      mn.at("inertia").fail_expected("an inertia >= lower_limits.inertia (" +
                                     std::to_string(p.lower_limits.inertia) + " kg m^2)");
    }
    if (a.damping < p.lower_limits.damping) {
      mn.at("damping").fail_expected("a damping >= lower_limits.damping (" +
                                     std::to_string(p.lower_limits.damping) + " N m s/rad)");
    }
    if (a.stiffness < p.lower_limits.stiffness) {
      mn.at("stiffness")
          .fail_expected("a stiffness >= lower_limits.stiffness (" +
                         std::to_string(p.lower_limits.stiffness) + " N m/rad)");
    }
    p.modes[mode_index(m)] = a;
  }

  const Eigen::MatrixXd tm =
      root.matrix("transition_matrix", 3, 3, Range::closed(0.0, 1.0, "probability"));
  validate_transition_matrix(root.at("transition_matrix"), tm);
  p.transition_matrix = tm;

  // How fast the person changes their own torque, per mode in which the ankle moves.
  const Node pr = root.at("push_rate");
  pr.expect_keys({"resistive", "passive"});
  for (OperationMode m : {OperationMode::kResistive, OperationMode::kPassive}) {
    p.push_rate[mode_index(m)] = pr.number(mode_name(m), Range::closed(0.0, kMaxPushRate, "N m/s"));
  }

  const Node md = root.at("mode_detector");
  md.expect_keys({"cutoff_frequency", "fixed_max_velocity", "resistive_max_velocity",
                  "angle_threshold", "dwell_time"});
  const double nyquist = 0.5 / sample_time;
  file.mode_detector.cutoff_frequency =
      md.number("cutoff_frequency", Range{0.0, nyquist, false, false, "Hz, below Nyquist"});
  // Eq. 38's rho = 2 pi f_c T_s must lie in (0, 1) for the filter to be a stable low-pass.
  if (2.0 * std::numbers::pi * file.mode_detector.cutoff_frequency * sample_time >= 1.0) {
    md.at("cutoff_frequency")
        .fail_expected("f_c with 2 pi f_c T_s < 1 (Eq. 38), i.e. f_c < " +
                       std::to_string(1.0 / (2.0 * std::numbers::pi * sample_time)) + " Hz");
  }
  // Eq. 37's velocity thresholds: an ankle peaks at ~5 rad/s in gait; 50 rad/s is beyond any.
  file.mode_detector.fixed_max_velocity =
      md.number("fixed_max_velocity", Range::positive_up_to(50.0, "rad/s"));
  file.mode_detector.resistive_max_velocity =
      md.number("resistive_max_velocity", Range::positive_up_to(50.0, "rad/s"));
  if (file.mode_detector.resistive_max_velocity < file.mode_detector.fixed_max_velocity) {
    md.at("resistive_max_velocity")
        .fail_expected("a threshold >= fixed_max_velocity (Eq. 37 orders them)");
  }
  // Eq. 37's angle threshold: within the ankle's range of motion, |phi| < pi/2.
  file.mode_detector.angle_threshold =
      md.number("angle_threshold", Range::positive_up_to(std::numbers::pi / 2.0, "rad"));
  // A dwell of more than 10 s would hold a mode through a whole exercise repetition.
  file.mode_detector.dwell_time = md.number("dwell_time", Range::closed(0.0, 10.0, "s"));
  return file;
}

PatientFile load_patient(const std::filesystem::path& file, double sample_time) {
  return parse_patient(Node::load_file(file), sample_time);
}

}  // namespace seactl::config
