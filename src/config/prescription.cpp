#include "seactl/config/prescription.h"

#include <cstdio>
#include <numbers>

namespace seactl::config {
namespace {

// A human ankle's range of motion is about 20-30 deg of dorsiflexion and 40-50 deg of
// plantarflexion; pi/2 on either side of neutral bounds any, and neutral (0) lies inside it.
constexpr double kMaxAnkleExcursion = std::numbers::pi / 2.0;  // [rad]
// A healthy adult's maximal plantarflexion torque, about 150 N m (the patient file's bound on
// the voluntary torque): no therapy allows more interaction torque than a person can produce.
constexpr double kMaxInteractionTorque = 150.0;  // [N m]
// An ankle peaks at ~5 rad/s in gait; 50 rad/s is beyond any (the mode detector's bound).
constexpr double kMaxAnkleSpeed = 50.0;  // [rad/s]
// The wall's margin: beyond 0.5 rad (29 deg) it would fill a whole ankle's range.
constexpr double kMaxWallMargin = 0.5;  // [rad]
// A wall, like the impedance law, renders no more than a living ankle at full co-contraction
// (~1e3 N m/rad); the device check narrows it to the spring's.
constexpr double kMaxWallStiffness = 1e3;  // [N m/rad]
// The stiffest the law may render at the wall's edge, K_v + K_w, as a share of the spring's as
// the ankle sees it (K_s J^2 = 288 N m/rad). The spring's is the passivity bound of an SEA's
// rendered stiffness (Vallery et al., IEEE RAM 2008): necessary, not enough with the force
// loop's delay. On the rig design with the limpest patient (passive, Table 1: J_h 0.02 kg m^2,
// C_h 0.5 N m s/rad) a wall limit-cycles from ~110 N m/rad rendered (K_w 150 held at 0.27 rad:
// 95 % of the command's power above 50 Hz; K_w 250: the oscillation watchdog's stop); a third,
// 96 N m/rad, held at the edge is quiet (VirtualWallOnTheRig.*).
constexpr double kRenderedStiffnessShare = 1.0 / 3.0;

/// A number for an error message: 6 significant digits.
std::string text(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

}  // namespace

Prescription parse_prescription(const Node& root) {
  root.expect_keys({"name", "patient", "range_of_motion", "max_interaction_torque",
                    "max_ankle_speed", "impedance", "virtual_wall"});
  Prescription p;
  p.name = root.string("name");
  p.patient = root.string("patient");

  const Node rom = root.at("range_of_motion");
  rom.expect_keys({"lower", "upper"});
  p.angle_lower =
      rom.number("lower", Range{-kMaxAnkleExcursion, 0.0, true, false, "rad, below neutral (0)"});
  p.angle_upper =
      rom.number("upper", Range{0.0, kMaxAnkleExcursion, false, true, "rad, above neutral (0)"});

  p.max_interaction_torque =
      root.number("max_interaction_torque", Range::positive_up_to(kMaxInteractionTorque, "N m"));
  p.max_ankle_speed =
      root.number("max_ankle_speed", Range::positive_up_to(kMaxAnkleSpeed, "rad/s"));

  const Node imp = root.at("impedance");
  imp.expect_keys({"stiffness", "damping"});
  // The impedance a therapy renders (Eq. 22): no stiffer than a living ankle at full
  // co-contraction (~1e3 N m/rad; Table 3: K_v = 15) and no more damped than 100 N m s/rad
  // (Table 3: B_v = 5), which at the 0.35 rad/s of a slow exercise already resists with 35 N m.
  // Below 1 N m/rad (but not 0, no stiffness) it is far softer than any therapy renders: most
  // likely N m/deg (1 N m/deg = 57.3 N m/rad).
  p.impedance.stiffness = imp.number(
      "stiffness", Range::closed(0.0, 1e3, "N m/rad"),
      Plausible{1.0, 1e3, true, "a rendered ankle stiffness is 0 or 1 to 1000 N m/rad; N m/deg?"});
  p.impedance.damping = imp.number("damping", Range::closed(0.0, 100.0, "N m s/rad"));

  const Node wall = root.at("virtual_wall");
  wall.expect_keys({"margin", "stiffness"});
  p.wall_margin = wall.number("margin", Range::positive_up_to(kMaxWallMargin, "rad"));
  p.wall_stiffness =
      wall.number("stiffness", Range::positive_up_to(kMaxWallStiffness, "N m/rad"),
                  Plausible{1.0, kMaxWallStiffness, false,
                            "a wall softer than 1 N m/rad does not hold an ankle; N m/deg?"});
  // The two margins may not overlap: between them the ankle moves freely.
  const double half_range = 0.5 * (p.angle_upper - p.angle_lower);
  if (!(p.wall_margin < half_range)) {
    wall.at("margin").fail_expected("a margin below half the range of motion (" + text(half_range) +
                                    " rad), or the two walls overlap");
  }
  // The wall's torque at the edge, K_w m / 2, must stay below the prescribed torque: otherwise
  // the wall itself trips the interaction-torque limit before the edge.
  const double edge = 0.5 * p.wall_stiffness * p.wall_margin;
  if (!(edge < p.max_interaction_torque)) {
    wall.at("stiffness")
        .fail_expected("a wall whose torque at the edge, stiffness x margin / 2 = " + text(edge) +
                       " N m, is below max_interaction_torque (" + text(p.max_interaction_torque) +
                       " N m)");
  }
  return p;
}

void check_prescription(const Node& root, const Prescription& p, const PrescriptionDevice& d) {
  const std::string urdf = " (" + d.urdf_file + ", joint '" + d.ankle.name + "')";
  const Node rom = root.at("range_of_motion");
  // Strictly inside the device's travel: the range's edge (the compliant stop) must come before
  // the URDF's (the quick stop).
  if (!(p.angle_lower > d.ankle.lower)) {
    rom.at("lower").fail_expected("a lower edge above the device's, the URDF lower limit " +
                                  text(d.ankle.lower) + " rad" + urdf);
  }
  if (!(p.angle_upper < d.ankle.upper)) {
    rom.at("upper").fail_expected("an upper edge below the device's, the URDF upper limit " +
                                  text(d.ankle.upper) + " rad" + urdf);
  }
  if (!(p.max_interaction_torque < d.ankle.effort)) {
    root.at("max_interaction_torque")
        .fail_expected("a torque below the device's, the URDF effort " + text(d.ankle.effort) +
                       " N m" + urdf);
  }
  if (!(p.max_ankle_speed < d.ankle.velocity)) {
    root.at("max_ankle_speed")
        .fail_expected("a speed below the device's, the URDF velocity " + text(d.ankle.velocity) +
                       " rad/s" + urdf);
  }
  // At the edge the law renders K_v + K_w: at most a third of the spring's (see above).
  const double rendered = p.impedance.stiffness + p.wall_stiffness;
  const double most = kRenderedStiffnessShare * d.spring_stiffness;
  if (!(rendered <= most)) {
    root.at("virtual_wall")
        .at("stiffness")
        .fail_expected("a wall whose stiffness plus impedance.stiffness (" + text(rendered) +
                       " N m/rad) is at most a third of the spring's as the ankle sees it, K_s "
                       "J^2 / 3 = " +
                       text(most) + " N m/rad (stiffer, the force loop limit-cycles)");
  }
}

Prescription load_prescription(const std::filesystem::path& file, const PrescriptionDevice& device,
                               const std::string& patient_name) {
  const Node root = Node::load_file(file);
  Prescription p = parse_prescription(root);
  if (p.patient != patient_name) {
    root.at("patient").fail_expected("the run's patient '" + patient_name +
                                     "' (a prescription is written for one patient)");
  }
  check_prescription(root, p, device);
  return p;
}

}  // namespace seactl::config
