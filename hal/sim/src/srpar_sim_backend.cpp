#include "seactl/hal/sim/srpar_sim_backend.h"

#include <algorithm>
#include <cmath>

#include "seactl/hal/sim/srpar_plant.h"
#include "seactl/hal/sim/srpar_rig_plant.h"

namespace seactl::hal::sim {
namespace {

std::unique_ptr<SrparPhysics> make_physics(const config::SrparRig& run_rig,
                                           const config::SimOptions& o) {
  // The plant's own platform where the run gives one (sim.platform), else the run's.
  config::SrparRig rig = run_rig;
  if (o.platform) rig.platform = *o.platform;
  if (o.patient) rig.patient = *o.patient;
  if (o.drive_model == config::SimDriveModel::kRig) {
    // The drive's ticks are integrated exactly: sub-steps per sample become sub-steps per tick.
    const int ticks = static_cast<int>(
        std::lround(rig.platform.sample_time * rig.platform.rig_drive.current_loop_rate));
    return std::make_unique<SrparRigPlant>(rig.platform, rig.patient,
                                           std::max(1, o.substeps / ticks));
  }
  return std::make_unique<SrparPlant>(rig.platform, rig.patient, o.substeps);
}

}  // namespace

SrparSimBackend::SrparSimBackend(const config::SrparRig& rig, const config::SimOptions& options)
    : options_(options),
      switching_(options.mode_switching),
      transition_(options.patient ? options.patient->transition_matrix
                                  : rig.patient.transition_matrix),
      plant_(make_physics(rig, options)),
      drive_("epos_velocity_drive", DriveMode::kVelocity, rig.platform.drive.max_speed),
      encoder_("motor_encoder", rig.platform.motor_encoder.counts_per_rev),
      pot_("spring_potentiometer",
           LogTaperCalibration(rig.platform.spring_potentiometer.supply_voltage,
                               rig.platform.spring_potentiometer.travel,
                               rig.platform.spring_potentiometer.taper_base),
           static_cast<int>(rig.platform.spring_potentiometer.adc_bits)),
      components_{&drive_, &encoder_, &pot_, nullptr},
      rng_(options.seed),
      voluntary_torque_(options.patient_voluntary_torque
                            ? options.voluntary_torque
                            : std::array<SignalProfile, kNumOperationModes>{}),
      ankle_(options.patient ? options.patient->modes : rig.patient.modes) {
  if (options.emergency_stop.wired) {
    estop_.emplace("emergency_stop", options.emergency_stop);
    components_[3] = &*estop_;
  }
  if (options.activation_time_constant > 0.0) {
    activation_ = 1.0 - std::exp(-rig.platform.sample_time / options.activation_time_constant);
  }
  if (switching_.type == config::ModeSwitching::Type::kSchedule) {
    plant_->set_mode(switching_.modes.front());
  } else {
    plant_->set_mode(switching_.initial_mode);
    markov_period_samples_ =
        static_cast<std::uint64_t>(std::llround(switching_.markov_period / plant_->sample_time()));
  }
  measure();
}

void SrparSimBackend::set_patient_mode(OperationMode m) {
  if (m != plant_->mode()) mode_entry_time_ = time();
  plant_->set_mode(m);
}

void SrparSimBackend::update_mode() {
  if (switching_.type == config::ModeSwitching::Type::kSchedule) {
    const double t = time();
    while (schedule_index_ + 1 < switching_.times.size() &&
           switching_.times[schedule_index_ + 1] <= t + 1e-12) {
      ++schedule_index_;
    }
    set_patient_mode(switching_.modes[schedule_index_]);
    return;
  }
  if (sample_ % markov_period_samples_ != 0) return;
  // One Markov transition: draw the next mode from row theta of P (Eq. 35-36).
  const std::size_t row = mode_index(plant_->mode());
  const double r = uniform_(rng_);
  double cumulative = 0.0;
  std::size_t next = row;
  for (std::size_t j = 0; j < kNumOperationModes; ++j) {
    cumulative += transition_(static_cast<Eigen::Index>(row), static_cast<Eigen::Index>(j));
    if (r < cumulative) {
      next = j;
      break;
    }
  }
  set_patient_mode(mode_from_index(next));
}

void SrparSimBackend::measure() {
  const Measured now{plant_->motor_angle(),
                     pot_.calibration().deflection_to_voltage(plant_->spring_deflection()) +
                         options_.potentiometer_noise * noise_(rng_),
                     plant_->drive_measured_velocity(),
                     plant_->current() * plant_->platform().torque_constant, plant_->current()};
  const Measured& m = (options_.measurement_delay == 1 && have_previous_) ? previous_ : now;
  const std::uint64_t stamp =
      (options_.measurement_delay == 1 && have_previous_) ? sample_ - 1 : sample_;
  encoder_.measure(m.motor_angle, options_.quantize, stamp);
  pot_.measure(m.pot_voltage, options_.quantize, stamp);
  drive_.set_measurements(m.velocity, m.torque, m.current, stamp);
  previous_ = now;
  have_previous_ = true;
  if (estop_) estop_->measure(time(), sample_);
  truth_.sample = sample_;
  truth_.spring_force = plant_->spring_force();
  truth_.angle = plant_->ankle_angle();
  truth_.velocity = plant_->ankle_velocity();
  truth_.motor_velocity = plant_->motor_velocity();
  truth_.current = plant_->current();
  truth_.max_abs_current = plant_->max_abs_current();
  truth_.current_limited = plant_->current_limited();
  truth_.current_limited_fraction = plant_->current_limited_fraction();
  truth_.i2t_load = plant_->i2t_load();
  truth_.voltage_limited = plant_->voltage_limited();
  truth_.setpoint_rate_limited = plant_->setpoint_rate_limited();
  truth_.patient_mode = static_cast<std::uint8_t>(plant_->mode());
  truth_.disturbance_torque = tau_h_;
  truth_.patient_stiffness = ankle_[mode_index(plant_->mode())].stiffness;
  truth_.patient_damping = ankle_[mode_index(plant_->mode())].damping;
}

HalStatus SrparSimBackend::sync() {
  const DriveState state = drive_.power_state();
  double command = 0.0;
  PowerStage stage = PowerStage::kOff;
  if (state == DriveState::kEnabled) {
    // The command written `command_delay` samples ago (CANopen: applied at the next SYNC).
    std::copy_backward(commands_.begin(), commands_.end() - 1, commands_.end());
    commands_[0] = drive_.applied_command();
    command = commands_[static_cast<std::size_t>(options_.command_delay)];
    stage = PowerStage::kVelocityLoop;
  } else if (state == DriveState::kQuickStopActive) {
    commands_.fill(0.0);  // a command in flight is dropped: the drive's own ramp takes over
    // Quick stop: the setpoint ramps from the speed at entry to zero, then holds zero.
    if (last_state_ != DriveState::kQuickStopActive) {
      quick_stop_velocity_ = plant_->motor_velocity();
    }
    const double dv = plant_->platform().drive.quick_stop_deceleration * plant_->sample_time();
    quick_stop_velocity_ = std::abs(quick_stop_velocity_) <= dv
                               ? 0.0
                               : quick_stop_velocity_ - std::copysign(dv, quick_stop_velocity_);
    command = quick_stop_velocity_;
    stage = PowerStage::kVelocityLoop;
  }
  if (state == DriveState::kDisabled || state == DriveState::kFault) commands_.fill(0.0);
  last_state_ = state;
  const double target =
      voluntary_torque_[mode_index(plant_->mode())].value_at(time() - mode_entry_time_);
  voluntary_ = voluntary_started_ ? voluntary_ + activation_ * (target - voluntary_) : target;
  voluntary_started_ = true;
  tau_h_ = options_.disturbance_torque.value_at(time()) + voluntary_;
  plant_->step(command, tau_h_, stage);
  ++sample_;
  update_mode();
  measure();
  return HalStatus::kOk;
}

}  // namespace seactl::hal::sim
