#include "seactl/config/srpar_platform.h"

#include <cmath>

namespace seactl::config {

// Every number of the platform file has a two-sided range: the span of the hardware class (an
// ankle platform driven through a belt and a ball screw by a DC servo motor of the 10 W - 1 kW
// class on an EPOS-class drive), wide enough for any rig of that class and narrow enough that a
// typo of a few orders of magnitude (1e308, a lost decimal point) is refused at load instead of
// reaching the design model or the drive. Each bound says why below.
SrparPlatform parse_srpar_platform(const Node& root) {
  root.expect_keys({"name", "sample_time", "transmission", "motor", "spring", "platform", "drive",
                    "sensors", "urdf"});
  SrparPlatform p;
  p.name = root.string("name");
  p.sample_time = root.number("sample_time", Range::closed(1e-5, 0.1, "s"));

  const Node tr = root.at("transmission");
  tr.expect_keys({"pulley_ratio", "screw_lead", "jacobian", "nut_mass", "nut_damping",
                  "pulley_inertia", "pulley_damping"});
  // One belt stage: beyond 1:10 either way the small pulley has fewer teeth than a belt wraps.
  p.pulley_ratio = tr.number("pulley_ratio", Range::closed(0.1, 10.0, "-"));
  // Ball screws are made with leads from 0.5 mm (miniature) to 50 mm.
  p.screw_lead = tr.number("screw_lead", Range::closed(0.0005, 0.05, "m"));
  // J ~ l_1 of Eq. 6, the lever of the four-bar about the ankle: a foot is ~0.25 m long, so
  // 5 mm .. 0.5 m spans every linkage that fits under it.
  p.jacobian = tr.number("jacobian", Range::closed(0.005, 0.5, "m/rad"));
  // A ball nut with its carriage: up to 10 kg (Table 1: ~0).
  p.nut_mass = tr.number("nut_mass", Range::closed(0.0, 10.0, "kg"));
  // 1e5 N s/m dissipates 1 kW at 0.1 m/s: a seized screw, not a transmission (Table 1: ~0).
  p.nut_damping = tr.number("nut_damping", Range::closed(0.0, 1e5, "N s/m"));
  // A steel pulley of 10 cm radius and 3 cm width is ~1e-2 kg m^2 (Table 1: 5.5e-5).
  p.pulley_inertia = tr.number("pulley_inertia", Range::closed(0.0, 1e-2, "kg m^2"));
  // 0.1 N m s/rad drags 25 N m at 250 rad/s: more than the motor can deliver through the belt.
  p.pulley_damping = tr.number("pulley_damping", Range::closed(0.0, 0.1, "N m s/rad"));

  const Node motor = root.at("motor");
  motor.expect_keys({"model", "inertia", "damping", "torque_constant", "winding"});
  motor.string("model");
  // Rotor inertias of DC servo motors from 10 W to 1 kW: ~1 g cm^2 .. 1e5 g cm^2 (the RE 40 of
  // Table 1: 138 g cm^2); 0.1 g cm^2 .. 1e5 g cm^2 = 1e-8 .. 1e-2 kg m^2.
  p.motor_inertia = motor.number("inertia", Range::closed(1e-8, 1e-2, "kg m^2"));
  // 0.1 N m s/rad drags 52 N m at 5,000 rpm, ten times the stall torque of a 1 kW servo.
  p.motor_damping = motor.number("damping", Range::closed(0.0, 0.1, "N m s/rad"));
  // K_t of that class: a few mN m/A (small high-speed windings) to ~1 N m/A (low-speed
  // servos); 1e-3 .. 5 N m/A.
  p.torque_constant = motor.number("torque_constant", Range::closed(1e-3, 5.0, "N m/A"));
  const Node w = motor.at("winding");
  w.expect_keys({"resistance", "inductance", "rated_current", "thermal_time_constant"});
  // Terminal resistance and inductance of that class: 1 mohm .. 1 kohm, 0.1 uH .. 1 H (the
  // data sheets span ~0.03 ohm / 10 uH for 1 kW to ~100 ohm / 10 mH for 10 W windings).
  p.winding.resistance = w.number("resistance", Range::closed(1e-3, 1e3, "ohm"));
  p.winding.inductance = w.number("inductance", Range::closed(1e-7, 1.0, "H"));
  // Continuous current 10 mA .. 100 A, the span of the EPOS-class drives' outputs.
  p.winding.rated_current = w.number("rated_current", Range::closed(0.01, 100.0, "A"));
  // A winding's thermal time constant: seconds (small motors) to minutes; at most an hour.
  p.winding.thermal_time_constant =
      w.number("thermal_time_constant", Range::closed(0.1, 3600.0, "s"));

  const Node spring = root.at("spring");
  spring.expect_keys({"stiffness"});
  // K_s of an SEA's linear springs: below 1 N/mm the ankle's ~100 N forces deflect it past any
  // practical potentiometer travel; above 1e4 N/mm it is as stiff as the ball screw and nut
  // themselves (~1e7 .. 1e8 N/m), so the actuator is no longer series elastic (Table 1:
  // 320 N/mm).
  p.spring_stiffness = spring.number("stiffness", Range::closed(1e3, 1e7, "N/m"));

  const Node plat = root.at("platform");
  plat.expect_keys({"inertia", "damping"});
  // A foot plate: 1e-5 kg m^2 (a bare bracket) .. 1 kg m^2 (a 5 kg plate at 0.45 m); Table 1:
  // 0.0013.
  p.platform_inertia = plat.number("inertia", Range::closed(1e-5, 1.0, "kg m^2"));
  // Bearing and seal losses of the plate's axis; 100 N m s/rad would hold 35 N m at 0.35 rad/s,
  // as much as the ankle itself (Table 1: 3.5).
  p.platform_damping = plat.number("damping", Range::closed(0.0, 100.0, "N m s/rad"));

  const Node drive = root.at("drive");
  drive.expect_keys({"model", "velocity_kp", "velocity_ki", "current_limit", "max_speed",
                     "quick_stop_deceleration", "profile_acceleration", "rig_loops"});
  drive.string("model");
  // Table 1's velocity PI (read as the paper's idealized drive, see the README): K_p = 30.42,
  // K_i = 1230. Beyond 1e3 A/(rad/s) one encoder count of velocity noise would command
  // amperes over any current limit; K_i/K_p beyond 1e3 rad/s puts the PI's zero past the
  // velocity loop.
  p.drive.kp = drive.number("velocity_kp", Range::positive_up_to(1e3, "A/(rad/s)"));
  p.drive.ki = drive.number("velocity_ki", Range::closed(0.0, 1e6, "A/rad"));
  // The peak current of an EPOS-class drive: at most 100 A (EPOS2 70/10: 25 A).
  p.drive.current_limit = drive.number("current_limit", Range::positive_up_to(100.0, "A"));
  // 1e4 rad/s = 95,000 rpm, the fastest small DC motors; Table 1's drive: 5,000 rpm.
  p.drive.max_speed = drive.number("max_speed", Range::positive_up_to(1e4, "rad/s"));
  // The quick-stop ramp: from max_speed to standstill in no less than ~10 ms (1e6 rad/s^2 is
  // 1e4 rad/s in 10 ms); the drive's current limit decides the rest.
  p.drive.quick_stop_deceleration =
      drive.number("quick_stop_deceleration", Range::positive_up_to(1e6, "rad/s^2"));
  // PVM's set-point ramp, as 0x6083/0x6084 hold it (UNSIGNED32 rpm/s: at most 4.3e9 rpm/s =
  // 4.5e8 rad/s^2); below 1 rad/s^2 a set-point would take minutes to reach.
  p.drive.profile_acceleration =
      drive.number("profile_acceleration", Range::closed(1.0, 4.5e8, "rad/s^2"));

  if (p.drive.current_limit < p.winding.rated_current) {
    drive.at("current_limit")
        .fail_expected("a peak current >= motor.winding.rated_current (" +
                       std::to_string(p.winding.rated_current) + " A)");
  }
  const Node rl = drive.at("rig_loops");
  rl.expect_keys({"supply_voltage", "current_loop_rate", "velocity_loop_rate", "current_kp",
                  "current_ki", "velocity_kp", "velocity_ki", "velocity_filter"});
  RigDriveLoops& r = p.rig_drive;
  // EPOS-class drives run from 1 .. 70 V; 100 V leaves room for a bus of that class.
  r.supply_voltage = rl.number("supply_voltage", Range::closed(1.0, 100.0, "V"));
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
  // The current PI: K_p = L w_i and K_i = R w_i with the winding's ranges above and a crossover
  // w_i below 2 pi 10 kHz stay under 100 V/A and 1e7 V/(A s).
  r.current_kp = rl.number("current_kp", Range::positive_up_to(100.0, "V/A"));
  r.current_ki = rl.number("current_ki", Range::closed(0.0, 1e7, "V/(A s)"));
  // The velocity PI: K_p = w_v J_eq / K_t with w_v below 2 pi 1 kHz and the inertia and torque
  // constant ranges above stays under 100 A/(rad/s); K_i = K_p w_v / 4 under 1e5 A/rad.
  r.velocity_kp = rl.number("velocity_kp", Range::positive_up_to(100.0, "A/(rad/s)"));
  r.velocity_ki = rl.number("velocity_ki", Range::closed(0.0, 1e5, "A/rad"));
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
  // A potentiometer's reference: 0.5 .. 30 V (ADC references to industrial 24 V supplies).
  p.spring_potentiometer.supply_voltage =
      pot.number("supply_voltage", Range::closed(0.5, 30.0, "V"));
  // The spring's deflection range: 0.1 mm .. 200 mm of slide travel (Table 1's springs: +-5 mm
  // is +-1,600 N).
  p.spring_potentiometer.travel = pot.number("travel", Range::closed(1e-4, 0.2, "m"));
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
