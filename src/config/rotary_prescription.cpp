#include "seactl/config/rotary_prescription.h"

#include <cstdio>

#include "seactl/config/rotary_joint.h"

namespace seactl::config {
namespace {

/// A number for an error message: 6 significant digits.
std::string text(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

// A revolute joint's range, within two turns either way (the URDF's own bound for a revolute
// limit in this loader); the torque a cobot joint may be pushed with, at most 1000 N m (beyond
// any joint this controller drives); its speed, at most 100 rad/s.
constexpr double kMaxAngle = 4.0 * 3.14159265358979323846;  // [rad]
constexpr double kMaxSpringTorque = 1e3;                    // [N m]
constexpr double kMaxLinkSpeed = 100.0;                     // [rad/s]
constexpr std::size_t kMaxPayloadChanges = 8;               // RotaryCascadeParams'

}  // namespace

RotaryPrescription load_rotary_prescription(const Node& root, const UrdfJoint& link,
                                            const std::string& urdf_file,
                                            const std::string& joint_name) {
  root.expect_keys({"name", "joint", "range_of_motion", "max_spring_torque", "max_link_speed",
                    "payload", "payload_schedule"});
  RotaryPrescription p;
  p.name = root.string("name");
  p.joint = root.string("joint");
  if (p.joint != joint_name) {
    root.at("joint").fail_expected("the run's joint '" + joint_name +
                                   "' (a prescription is written for one joint)");
  }
  const std::string urdf = " (" + urdf_file + ", joint '" + link.name + "')";

  const Node rom = root.at("range_of_motion");
  rom.expect_keys({"lower", "upper"});
  p.angle_lower = rom.number("lower", Range::closed(-kMaxAngle, kMaxAngle, "rad"));
  p.angle_upper = rom.number("upper", Range::closed(-kMaxAngle, kMaxAngle, "rad"));
  if (!(p.angle_upper > p.angle_lower)) {
    rom.at("upper").fail_expected("an upper edge above the lower one (" + text(p.angle_lower) +
                                  " rad)");
  }
  // Strictly inside the device's travel: the range's edge (the braking stop) must come before
  // the URDF's (the quick stop). How far before is the run loader's check (the braking
  // distance at the prescribed speed).
  if (!(p.angle_lower > link.lower)) {
    rom.at("lower").fail_expected("a lower edge above the device's, the URDF lower limit " +
                                  text(link.lower) + " rad" + urdf);
  }
  if (!(p.angle_upper < link.upper)) {
    rom.at("upper").fail_expected("an upper edge below the device's, the URDF upper limit " +
                                  text(link.upper) + " rad" + urdf);
  }
  p.max_spring_torque =
      root.number("max_spring_torque", Range::positive_up_to(kMaxSpringTorque, "N m"));
  if (!(p.max_spring_torque < link.effort)) {
    root.at("max_spring_torque")
        .fail_expected("a torque below the device's, the URDF effort " + text(link.effort) +
                       " N m" + urdf);
  }
  p.max_link_speed = root.number("max_link_speed", Range::positive_up_to(kMaxLinkSpeed, "rad/s"));
  if (!(p.max_link_speed < link.velocity)) {
    root.at("max_link_speed")
        .fail_expected("a speed below the device's, the URDF velocity " + text(link.velocity) +
                       " rad/s" + urdf);
  }

  p.payload_file = root.path("payload");
  p.payload = load_payload(p.payload_file);
  if (const std::optional<Node> sched = root.find("payload_schedule")) {
    sched->expect_sequence();
    if (sched->size() > kMaxPayloadChanges) sched->fail_expected("at most 8 payload changes");
    double last = 0.0;
    for (std::size_t i = 0; i < sched->size(); ++i) {
      const Node e = (*sched)[i];
      e.expect_keys({"time", "payload"});
      PlannedPayload c;
      c.time = e.number("time", Range{0.0, 30.0 * 86400.0, false, false,
                                      "s, after the start and within 30 days"});
      if (i > 0 && !(c.time > last)) e.at("time").fail_expected("times strictly increasing");
      last = c.time;
      c.file = e.path("payload");
      c.payload = load_payload(c.file);
      p.payload_schedule.push_back(std::move(c));
    }
  }
  return p;
}

}  // namespace seactl::config
