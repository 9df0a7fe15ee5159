#include "seactl/config/rotary_joint.h"

namespace seactl::config {

RotaryJoint parse_rotary_joint(const Node& root) {
  root.expect_keys(
      {"name", "sample_time", "motor", "spring", "backlash", "drive", "sensors", "urdf"});
  RotaryJoint j;
  j.name = root.string("name");
  j.sample_time = root.number("sample_time", Range::closed(1e-5, 0.1, "s"));
  const Node motor = root.at("motor");
  motor.expect_keys({"inertia", "viscous_friction", "coulomb_friction"});
  j.motor_inertia = motor.number("inertia", Range::positive("kg m^2"));
  j.motor_viscous = motor.number("viscous_friction", Range::non_negative("N m s/rad"));
  j.motor_coulomb = motor.number("coulomb_friction", Range::non_negative("N m"));
  const Node spring = root.at("spring");
  spring.expect_keys({"stiffness", "damping"});
  j.spring_stiffness = spring.number("stiffness", Range::positive("N m/rad"));
  j.spring_damping = spring.number("damping", Range::non_negative("N m s/rad"));
  j.backlash = root.number("backlash", Range::closed(0.0, 0.5, "rad"));
  const Node drive = root.at("drive");
  drive.expect_keys({"max_torque"});
  j.max_torque = drive.number("max_torque", Range::positive("N m"));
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
  p.mass = root.number("mass", Range::non_negative("kg"));
  p.axis_inertia = root.number("axis_inertia", Range::non_negative("kg m^2"));
  return p;
}

Payload load_payload(const std::filesystem::path& file) {
  return parse_payload(Node::load_file(file));
}

}  // namespace seactl::config
