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
  motor.expect_keys({"model", "inertia", "damping", "torque_constant", "winding"});
  motor.string("model");
  p.motor_inertia = motor.number("inertia", Range::positive("kg m^2"));
  p.motor_damping = motor.number("damping", Range::non_negative("N m s/rad"));
  p.torque_constant = motor.number("torque_constant", Range::positive("N m/A"));
  const Node w = motor.at("winding");
  w.expect_keys({"resistance", "inductance", "rated_current", "thermal_time_constant"});
  p.winding.resistance = w.number("resistance", Range::positive("ohm"));
  p.winding.inductance = w.number("inductance", Range::positive("H"));
  p.winding.rated_current = w.number("rated_current", Range::positive("A"));
  p.winding.thermal_time_constant = w.number("thermal_time_constant", Range::positive("s"));

  const Node spring = root.at("spring");
  spring.expect_keys({"stiffness"});
  p.spring_stiffness = spring.number("stiffness", Range::positive("N/m"));

  const Node plat = root.at("platform");
  plat.expect_keys({"inertia", "damping"});
  p.platform_inertia = plat.number("inertia", Range::positive("kg m^2"));
  p.platform_damping = plat.number("damping", Range::non_negative("N m s/rad"));

  const Node drive = root.at("drive");
  drive.expect_keys({"model", "velocity_kp", "velocity_ki", "current_limit", "max_speed",
                     "quick_stop_deceleration", "rig_loops"});
  drive.string("model");
  p.drive.kp = drive.number("velocity_kp", Range::positive("A/(rad/s)"));
  p.drive.ki = drive.number("velocity_ki", Range::non_negative("A/rad"));
  p.drive.current_limit = drive.number("current_limit", Range::positive("A"));
  p.drive.max_speed = drive.number("max_speed", Range::positive("rad/s"));
  p.drive.quick_stop_deceleration =
      drive.number("quick_stop_deceleration", Range::positive("rad/s^2"));

  if (p.drive.current_limit < p.winding.rated_current) {
    drive.at("current_limit")
        .fail_expected("a peak current >= motor.winding.rated_current (" +
                       std::to_string(p.winding.rated_current) + " A)");
  }
  const Node rl = drive.at("rig_loops");
  rl.expect_keys({"supply_voltage", "current_loop_rate", "velocity_loop_rate", "current_kp",
                  "current_ki", "velocity_kp", "velocity_ki", "velocity_filter"});
  RigDriveLoops& r = p.rig_drive;
  r.supply_voltage = rl.number("supply_voltage", Range::positive("V"));
  r.velocity_loop_rate = rl.number("velocity_loop_rate", Range::closed(1.0, 1e5, "Hz"));
  r.current_loop_rate = rl.number("current_loop_rate", Range::closed(1.0, 1e6, "Hz"));
  const auto whole = [](double ratio) {
    return ratio >= 1.0 - 1e-9 && std::abs(ratio - std::round(ratio)) < 1e-9 * ratio;
  };
  if (!whole(r.velocity_loop_rate * p.sample_time)) {
    rl.at("velocity_loop_rate")
        .fail_expected("a whole multiple of the control loop's rate (1 / sample_time)");
  }
  if (!whole(r.current_loop_rate / r.velocity_loop_rate)) {
    rl.at("current_loop_rate").fail_expected("a whole multiple of velocity_loop_rate");
  }
  r.current_kp = rl.number("current_kp", Range::positive("V/A"));
  r.current_ki = rl.number("current_ki", Range::non_negative("V/(A s)"));
  r.velocity_kp = rl.number("velocity_kp", Range::positive("A/(rad/s)"));
  r.velocity_ki = rl.number("velocity_ki", Range::non_negative("A/rad"));
  r.velocity_filter =
      rl.number("velocity_filter", Range{0.0, 0.5 * r.velocity_loop_rate, false, false,
                                         "Hz, below the velocity loop's Nyquist frequency"});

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
