#include "seactl/experiments/rotary_identification.h"

#include <cmath>
#include <cstdio>
#include <optional>
#include <sstream>
#include <vector>

#include "seactl/control/sea_tuning_rules.h"
#include "seactl/experiments/identification_text.h"
#include "seactl/experiments/trapezoid_experiment.h"
#include "seactl/loop/loop_observer.h"

namespace seactl::experiments {
namespace {

/// The two encoders of every controlled cycle, into storage reserved before the run (on_cycle
/// runs in the loop's thread: it appends within the capacity, never allocating).
class EncoderRecorder final : public loop::LoopObserver {
 public:
  explicit EncoderRecorder(std::size_t capacity) {
    for (auto* v : {&motor, &link, &torque, &velocity}) v->reserve(capacity);
  }
  void on_cycle(const loop::CycleRecord& r) noexcept override {
    if (!r.controlled || motor.size() == motor.capacity()) return;
    motor.push_back(r.sample.motor_angle);
    link.push_back(r.sample.ankle_angle);  // the rotary joint's link angle q, its encoder's
    torque.push_back(r.drive.torque);      // the drive's torque actual (CST: 0x6077)
    velocity.push_back(r.drive.velocity);
  }
  std::vector<double> motor, link, torque, velocity;
};

const auto& num = config::measured_text;
const auto& estimate = identification_estimate;

}  // namespace

RotaryIdentification identify_rotary(const config::RunConfig& base,
                                     const RotaryIdentificationOptions& o,
                                     const run::RunHooks& hooks) {
  // Sec. 4's trapezoid with the run file's own payload (or the one given) and the gains
  // scheduled for it (experiment_trapezoid throws for a run that is not the rotary cascade's):
  // the joint as the lab has it mounted. The recorder's storage is reserved for every cycle.
  EncoderRecorder rec(static_cast<std::size_t>(trapezoid_config(base, o.payload, false).cycles()) +
                      1);
  run::RunHooks h = hooks;
  h.observers.insert(h.observers.begin(), &rec);
  const TrapezoidReport t = experiment_trapezoid(base, o.payload, false, h);
  const TrapezoidFigures& f = t.figures;
  RotaryIdentification id;
  id.run = t.run;
  id.payload = t.payload;
  id.file_inertia = t.link_inertia;
  id.peak_torque = f.max_abs_torque;
  id.torque_limit = base.rotary->joint.max_torque;
  id.i2t_peak = id.run.watchdog_peaks.i2t_load;
  id.samples = rec.motor.size();
  id.limits = rotary_limits_bound(f, id.i2t_peak, id.torque_limit, o.torque_share, o.i2t_limit);
  id.limits_bound = !id.limits.empty();
  if (!id.completed()) return id;  // the caller reports the stop; nothing to fit
  identification::LinkLoadFitOptions fo;
  fo.sample_time = base.rotary->joint.sample_time;
  fo.spring_stiffness = base.rotary->joint.spring_stiffness;
  id.link = identification::fit_link_load(rec.motor, rec.link, fo);
  id.payload_differs = std::abs(id.link.inertia.value - id.file_inertia) >
                       RotaryIdentification::kPayloadTolerance * id.file_inertia;
  // The motor's side on the link's J_l: its inertia and friction, from the drive's torque.
  identification::MotorFrictionFitOptions mo;
  mo.sample_time = fo.sample_time;
  mo.link_inertia = id.link.inertia.value;
  id.motor = identification::fit_motor_friction(rec.torque, rec.velocity, rec.motor, rec.link, mo);
  return id;
}

IdentifiedPayload identified_payload(const RotaryIdentification& id, const config::RunConfig& base,
                                     double mass, const std::string& name) {
  IdentifiedPayload p;
  p.payload.name = name;
  p.payload.mass = mass;
  p.link_inertia = id.link.inertia.value;
  p.link_inertia_ci95 = id.link.inertia.ci95;
  p.urdf_link_inertia = base.rotary->urdf_joint.child_axis_inertia;
  char b[400];
  if (!id.completed()) {
    p.why = "the identification's run did not complete: " + id.run.stop_reason;
    return p;
  }
  if (id.limits_bound) {
    p.why = "a limit bound during the identification (" + id.limits + ")";
    return p;
  }
  const double added = p.link_inertia - p.urdf_link_inertia;
  if (added < -p.link_inertia_ci95) {
    std::snprintf(b, sizeof b,
                  "the link measures J_l %.4f +- %.4f kg m^2, less than the URDF's link %s alone "
                  "(%.4f): is the URDF's link this joint's?",
                  p.link_inertia, p.link_inertia_ci95, base.rotary->urdf_joint.child_link.c_str(),
                  p.urdf_link_inertia);
    p.why = b;
    return p;
  }
  // Within its interval of none, it is none (the payload file's check: no inertia without
  // mass, so the bare link's 0 kg reads as it is); said in the file and by the command.
  p.within_interval_of_none = std::abs(added) <= p.link_inertia_ci95;
  p.payload.axis_inertia = p.within_interval_of_none ? 0.0 : added;
  // The payload file's own ranges (config/rotary_joint.cpp parse_payload).
  if (!(mass >= 0.0 && mass <= 20.0)) {
    std::snprintf(b, sizeof b, "--mass %.6g: expected the payload's mass, 0 to 20 kg", mass);
    p.why = b;
    return p;
  }
  if (p.payload.axis_inertia > mass * 1.0 * 1.0) {
    std::snprintf(b, sizeof b,
                  "--mass %.6g kg cannot carry the measured %.4f kg m^2 about the axis (at most "
                  "mass x (1 m)^2): is the mass the payload's?",
                  mass, p.payload.axis_inertia);
    p.why = b;
    return p;
  }
  const RotaryJoint& j = base.rotary->joint;
  const RotaryJointLinearModel m = linear_model(j, p.link_inertia);
  if (const TuningStatus s =
          validate_tuning_input(m, base.controller.rotary.cascade.velocity_crossover);
      s != TuningStatus::kOk) {
    std::snprintf(b, sizeof b, "the tuning rules refuse J_l %.4f kg m^2: %s", p.link_inertia,
                  std::string(to_string(s)).c_str());
    p.why = b;
    return p;
  }
  p.ok = true;
  return p;
}

std::string identified_payload_yaml(const IdentifiedPayload& p, const RotaryIdentification& id,
                                    const config::RunConfig& base) {
  std::ostringstream y;
  y << kPayloadIdentificationMarker << " the payload mounted on the joint of the run file\n"
    << "# " << base.file.string() << " (config_hash " << base.config_hash << ", "
    << (base.backend == config::BackendKind::kEpos ? "epos" : "sim")
    << " backend), measured over Sec. 4's trapezoid\n"
    << "# (" << id.samples << " samples, peak torque " << num(id.peak_torque) << " N m, I2t "
    << num(id.i2t_peak) << "): the link's J_l " << estimate(id.link.inertia) << " kg m^2 (95 %),\n"
    << "# the URDF link's own " << num(p.urdf_link_inertia)
    << " of it. The mass is the one given (--mass): inertia does not give it.\n";
  if (p.within_interval_of_none) {
    y << "# The link measured the URDF link's own, within its interval: no inertia added.\n";
  }
  y << "name: " << p.payload.name << "\n";
  y << "mass: " << num(p.payload.mass) << "              # [kg], weighed\n";
  y << "axis_inertia: " << num(p.payload.axis_inertia) << "   # [kg m^2] = J_l "
    << num(p.link_inertia) << " - " << num(p.urdf_link_inertia) << ", +- "
    << num(p.link_inertia_ci95) << "\n";
  return y.str();
}

std::string rotary_identification_yaml(const RotaryIdentification& id,
                                       const config::RunConfig& base,
                                       const RotaryIdentificationOptions& o) {
  const RotaryJoint& j = base.rotary->joint;
  std::ostringstream y;
  y << "# seactl identify: the rotary joint's link side, measured on the joint of the run file\n"
       "# below over Sec. 4's trapezoid (its payload, its gains), no limit bound. Intervals are\n"
       "# 95 % (delete-one-segment jackknife over 8 parts of the record).\n";
  y << "kind: seactl_identification\n";
  y << "rig: fourbythree_joint\n";
  y << "run_file: " << base.file.string() << "\n";
  y << "config_hash: " << base.config_hash << "\n";
  y << "backend: " << (base.backend == config::BackendKind::kEpos ? "epos" : "sim") << "\n";
  y << "sample_time: " << num(j.sample_time) << "\n";
  y << "excitation:\n";
  y << "  type: trapezoid      # Sec. 4, the cascade in closed loop\n";
  y << "  samples: " << id.samples << "\n";
  y << "  acceleration_rms: " << num(id.link.excitation)
    << "   # [rad/s^2], the link's, through the fit's 5 Hz filter\n";
  y << "small_signal:         # each below its bound, or the identification is refused\n";
  y << "  peak_torque: " << num(id.peak_torque) << "   # [N m] of the joint's "
    << num(id.torque_limit) << " (bound: " << num(o.torque_share) << " of it)\n";
  y << "  i2t: " << num(id.i2t_peak) << "   # of fold-back (bound: " << num(o.i2t_limit) << ")\n";
  y << "payload:\n";
  y << "  name: " << id.payload << "\n";
  y << "  file_link_inertia: " << num(id.file_inertia)
    << "   # [kg m^2]: the URDF link's and the payload file's\n";
  y << "link:                 # J_l q'' = k dz_b(theta - q) + h (theta - q)', k the joint file's "
    << num(j.spring_stiffness) << " N m/rad\n";
  y << "  inertia: " << estimate(id.link.inertia) << "   # J_l [kg m^2], with the payload\n";
  y << "  spring_damping: " << estimate(id.link.damping) << "   # h [N m s/rad] (the joint file's "
    << num(j.spring_damping) << ")\n";
  y << "  backlash: " << estimate(id.link.backlash) << "   # [rad], total width (the joint file's "
    << num(j.backlash) << ")\n";
  y << "  residual_share: " << num(id.link.residual_share)
    << "   # of the link's acceleration the model leaves unexplained\n";
  y << "motor:                # J_m theta'' + f_m theta' + C_m sgn(theta') = tau - J_l q'', tau "
       "the "
       "drive's\n";
  y << "  inertia: " << estimate(id.motor.inertia) << "   # J_m [kg m^2] (the joint file's "
    << num(j.motor_inertia) << ")\n";
  y << "  viscous_friction: " << estimate(id.motor.viscous)
    << "   # f_m [N m s/rad] (the joint file's " << num(j.motor_viscous) << ")\n";
  y << "  coulomb_friction: " << estimate(id.motor.coulomb) << "   # C_m [N m] (the joint file's "
    << num(j.motor_coulomb) << ")\n";
  y << "  residual_share: " << num(id.motor.residual_share)
    << "   # of the motor's torque the model leaves unexplained\n";
  return y.str();
}

}  // namespace seactl::experiments
