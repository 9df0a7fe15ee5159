#include "seactl/config/srpar_platform.h"

#include <cmath>

namespace seactl::config {

SrparPlatform parse_srpar_platform(const Node& root) {
  root.expect_keys({"name", "sample_time", "transmission", "motor", "spring", "platform", "drive",
                    "sensors", "urdf"});
  SrparPlatform p;
  p.name = root.string("name");
  p.sample_time = root.number("sample_time", Range::closed(1e-5, 0.1, "s"));

  const Node tr = root.at("transmission");
  tr.expect_keys({"pulley_ratio", "screw_lead", "jacobian", "nut_mass", "nut_damping",
                  "pulley_inertia", "pulley_damping"});
  p.pulley_ratio = tr.number("pulley_ratio", Range::positive("-"));
  p.screw_lead = tr.number("screw_lead", Range::positive("m"));
  p.jacobian = tr.number("jacobian", Range::positive("m/rad"));
  p.nut_mass = tr.number("nut_mass", Range::non_negative("kg"));
  p.nut_damping = tr.number("nut_damping", Range::non_negative("N s/m"));
  p.pulley_inertia = tr.number("pulley_inertia", Range::non_negative("kg m^2"));
  p.pulley_damping = tr.number("pulley_damping", Range::non_negative("N m s/rad"));

  const Node motor = root.at("motor");
  motor.expect_keys({"model", "inertia", "damping", "torque_constant"});
  motor.string("model");
  p.motor_inertia = motor.number("inertia", Range::positive("kg m^2"));
  p.motor_damping = motor.number("damping", Range::non_negative("N m s/rad"));
  p.torque_constant = motor.number("torque_constant", Range::positive("N m/A"));

  const Node spring = root.at("spring");
  spring.expect_keys({"stiffness"});
  p.spring_stiffness = spring.number("stiffness", Range::positive("N/m"));

  const Node plat = root.at("platform");
  plat.expect_keys({"inertia", "damping"});
  p.platform_inertia = plat.number("inertia", Range::positive("kg m^2"));
  p.platform_damping = plat.number("damping", Range::non_negative("N m s/rad"));

  const Node drive = root.at("drive");
  drive.expect_keys({"model", "velocity_kp", "velocity_ki", "current_limit", "max_speed",
                     "quick_stop_deceleration"});
  drive.string("model");
  p.drive.kp = drive.number("velocity_kp", Range::positive("A/(rad/s)"));
  p.drive.ki = drive.number("velocity_ki", Range::non_negative("A/rad"));
  p.drive.current_limit = drive.number("current_limit", Range::positive("A"));
  p.drive.max_speed = drive.number("max_speed", Range::positive("rad/s"));
  p.drive.quick_stop_deceleration =
      drive.number("quick_stop_deceleration", Range::positive("rad/s^2"));

  const Node sensors = root.at("sensors");
  sensors.expect_keys({"motor_encoder", "spring_potentiometer"});
  const Node enc = sensors.at("motor_encoder");
  enc.expect_keys({"counts_per_rev"});
  p.motor_encoder.counts_per_rev = enc.integer("counts_per_rev", 4, 1LL << 32);
  const Node pot = sensors.at("spring_potentiometer");
  pot.expect_keys({"supply_voltage", "travel", "taper_base", "adc_bits"});
  p.spring_potentiometer.supply_voltage = pot.number("supply_voltage", Range::positive("V"));
  p.spring_potentiometer.travel = pot.number("travel", Range::positive("m"));
  p.spring_potentiometer.taper_base =
      pot.number("taper_base", Range{1.0, 1e6, false, true, "- (> 1: logarithmic taper)"});
  p.spring_potentiometer.adc_bits = pot.integer("adc_bits", 8, 24);

  const Node urdf = root.at("urdf");
  urdf.expect_keys({"file", "ankle_joint", "foot_link"});
  p.urdf_file = urdf.path("file");
  p.ankle_joint = urdf.string("ankle_joint");
  p.foot_link = urdf.string("foot_link");

  // The EPOS speed limit must be reachable by the nut within the potentiometer travel's meaning;
  // the only cross-check that is physics rather than taste: a positive equivalent mass.
  if (!(p.m_meq() > 0.0)) tr.fail("the equivalent mass M_meq of Eq. 2 must be positive");
  return p;
}

SrparPlatform load_srpar_platform(const std::filesystem::path& file) {
  return parse_srpar_platform(Node::load_file(file));
}

}  // namespace seactl::config
