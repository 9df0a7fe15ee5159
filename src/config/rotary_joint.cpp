#include "seactl/config/rotary_joint.h"

namespace seactl::config {

// Every number of the joint and payload files has a two-sided range: the span of the hardware
// class (a cobot joint: a servo motor through a harmonic drive, a torsional spring, a link;
// Table 10 of Ghidini et al.), so that a typo of orders of magnitude is refused at load.
RotaryJoint parse_rotary_joint(const Node& root) {
  root.expect_keys(
      {"name", "sample_time", "motor", "spring", "backlash", "drive", "sensors", "urdf"});
  RotaryJoint j;
  j.name = root.string("name");
  j.sample_time = root.number("sample_time", Range::closed(1e-5, 0.1, "s"));
  const Node motor = root.at("motor");
  motor.expect_keys({"inertia", "viscous_friction", "coulomb_friction"});
  // J_m seen at the link: a rotor of 1e-5 .. 1e-3 kg m^2 through a harmonic drive of 50 .. 160
  // reflects 0.025 .. 25 kg m^2 (Table 10: 0.883); 1e-3 .. 100 kg m^2 spans the class.
  j.motor_inertia = motor.number("inertia", Range::closed(1e-3, 100.0, "kg m^2"));
  // f_m at the link: 500 N m s/rad would drag 1,500 N m at 3 rad/s, beyond any joint of the
  // class (Table 10: 6.97).
  j.motor_viscous = motor.number("viscous_friction", Range::closed(0.0, 500.0, "N m s/rad"));
  j.motor_coulomb = motor.number("coulomb_friction", Range::closed(0.0, 500.0, "N m"));
  const Node spring = root.at("spring");
  spring.expect_keys({"stiffness", "damping"});
  // Torsional SEA springs span ~100 .. 10,000 N m/rad (Table 10: 735); at 1e5 the spring is as
  // stiff as the harmonic drive itself, below 10 a 40 N m load winds it past a full turn.
  j.spring_stiffness = spring.number("stiffness", Range::closed(10.0, 1e5, "N m/rad"));
  // h: a metal spring's damping ratio h / (2 sqrt(k J_m)) is ~0.01 .. 0.2 (Table 10: 0.15);
  // 100 N m s/rad is a ratio above 1 for every stiffness and inertia of the class up to
  // k J_m = 2,500 N m kg/rad.
  j.spring_damping = spring.number("damping", Range::closed(0.0, 100.0, "N m s/rad"));
  j.backlash = root.number("backlash", Range::closed(0.0, 0.5, "rad"));
  const Node drive = root.at("drive");
  drive.expect_keys({"max_torque", "gear_ratio", "motor_rated_torque", "motor_torque_constant",
                     "motor_thermal_time_constant"});
  // Joints of the class deliver up to a few hundred N m at the link (FourByThree: 40 N m).
  j.max_torque = drive.number("max_torque", Range::positive_up_to(500.0, "N m"));
  // The motor behind the drive (an EPOS in CST: its torques are per mille of the motor's rated
  // torque). Harmonic drives span ratios of 30 .. 320, a direct drive is 1; servo motors of the
  // class have rated torques of a few mN m to tens of N m and K_t of a few mN m/A to a few N m/A.
  j.gear_ratio = drive.number("gear_ratio", Range::closed(1.0, 1000.0, ""));
  j.motor_rated_torque = drive.number("motor_rated_torque", Range::closed(1e-3, 100.0, "N m"));
  j.motor_torque_constant =
      drive.number("motor_torque_constant", Range::closed(1e-3, 5.0, "N m/A"));
  // A winding's thermal time constant: seconds (small motors) to minutes; at most an hour (as
  // the SRPAR platform's winding.thermal_time_constant).
  j.motor_thermal_time_constant =
      drive.number("motor_thermal_time_constant", Range::closed(1.0, 3600.0, "s"));
  // 0x6071 is an INTEGER16 of per mille: the drive's torque must fit in 32,767 of them.
  const double per_mille = j.gear_ratio * j.motor_rated_torque * 1e-3;  // [N m] at theta
  if (j.max_torque > 32767.0 * per_mille) {
    drive.at("max_torque")
        .fail_expected("at most 32,767 per mille of gear_ratio x motor_rated_torque (" +
                       std::to_string(32767.0 * per_mille) + " N m): 0x6071 is an INTEGER16");
  }
  // Static friction the drive cannot overcome would leave the joint stuck whatever it commands.
  if (j.motor_coulomb >= j.max_torque) {
    motor.at("coulomb_friction")
        .fail_expected("a Coulomb friction below drive.max_torque (" +
                       std::to_string(j.max_torque) + " N m)");
  }
  const Node sensors = root.at("sensors");
  sensors.expect_keys({"motor_encoder", "link_encoder"});
  const Node me = sensors.at("motor_encoder");
  me.expect_keys({"counts_per_rev"});
  j.motor_encoder.counts_per_rev = me.integer("counts_per_rev", 4, 1LL << 32);
  const Node le = sensors.at("link_encoder");
  le.expect_keys({"counts_per_rev"});
  j.link_encoder.counts_per_rev = le.integer("counts_per_rev", 4, 1LL << 32);
  const Node urdf = root.at("urdf");
  urdf.expect_keys({"file", "joint", "link"});
  j.urdf_file = urdf.path("file");
  j.joint = urdf.string("joint");
  j.link = urdf.string("link");
  return j;
}

RotaryJoint load_rotary_joint(const std::filesystem::path& file) {
  return parse_rotary_joint(Node::load_file(file));
}

Payload parse_payload(const Node& root) {
  root.expect_keys({"name", "mass", "axis_inertia"});
  Payload p;
  p.name = root.string("name");
  // Collaborative arms of the class carry up to ~20 kg at the flange (Table 11: up to 5 kg).
  p.mass = root.number("mass", Range::closed(0.0, 20.0, "kg"));
  // A payload's inertia about the joint axis is m r^2 with r its radius of gyration about the
  // axis, at most the arm's reach (~1 m): so 0 <= I <= m (1 m)^2, and no inertia without mass.
  // Table 11's disks: r = sqrt(0.864 / 5) = 0.42 m.
  constexpr double kMaxRadiusOfGyration = 1.0;  // [m]
  p.axis_inertia = root.number(
      "axis_inertia", Range::closed(0.0, p.mass * kMaxRadiusOfGyration * kMaxRadiusOfGyration,
                                    "kg m^2, at most mass x (1 m)^2"));
  return p;
}

Payload load_payload(const std::filesystem::path& file) {
  return parse_payload(Node::load_file(file));
}

}  // namespace seactl::config
