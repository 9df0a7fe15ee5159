#pragma once

#include <Eigen/Core>
#include <array>

#include "seactl/hal/sim/epos_drive_model.h"
#include "seactl/hal/sim/srpar_physics.h"
#include "seactl/model/patient.h"
#include "seactl/model/srpar_platform.h"

namespace seactl::hal::sim {

/// The SRPAR-human physics (Eqs. 1-10, Table 1) driven by a rig-like EPOS: the motor's winding
/// and back-EMF, and the drive's own current and velocity loops (EposDriveModel) at their own
/// rates.
///
/// State x = [X_w, V_w, X_l, V_l, i], inputs u = [v, tau_h]:
///   M_meq dV_w = rho N_p K_t i - B_meq V_w - F_s            (Eqs. 1-3)
///   M_l   dV_l = F_s - tau_h / J - B_l V_l - K_l X_l         (Eqs. 7-8)
///   L     di   = v - R i - K_t rho N_p V_w                   (winding; K_e = K_t in SI)
/// Between two current-loop ticks the drive holds the voltage, so each tick is integrated
/// exactly (zero-order hold, matrix exponential, per mode) in `substeps` equal parts: the drive's
/// limits act at its own sample instants as on the real drive, and no integration artifact can
/// make the current flip between its limits. With the power stage off the winding carries no
/// current (the bridge is open) and the mechanics coast.
/// Pinocchio-style: the constructor precomputes everything, step() allocates nothing.
class SrparRigPlant final : public SrparPhysics {
 public:
  static constexpr int kStates = 5;
  using State = Eigen::Matrix<double, kStates, 1>;

  /// `substeps`: integration sub-steps per current-loop tick (the result does not depend on
  /// it beyond rounding: each is exact).
  SrparRigPlant(const SrparPlatform& platform, const Patient& patient, int substeps);

  void reset();
  const State& state() const { return x_; }
  void set_mode(OperationMode mode) override { mode_ = mode; }
  OperationMode mode() const override { return mode_; }
  void step(double velocity_setpoint, double patient_torque, PowerStage stage) override;

  double spring_force() const override;
  double spring_deflection() const override;
  double motor_angle() const override;
  double motor_velocity() const override;
  double ankle_angle() const override;
  double ankle_velocity() const override;
  double current() const override { return x_(4); }
  double max_abs_current() const override { return max_abs_current_; }
  double current_limited_fraction() const override { return limited_fraction_; }
  double i2t_load() const override { return drive_.i2t_load(); }
  bool voltage_limited() const override { return voltage_limited_; }
  bool setpoint_rate_limited() const override { return setpoint_rate_limited_; }
  double drive_measured_velocity() const override { return drive_.measured_velocity(); }
  double voltage() const { return voltage_; }  ///< of the last tick [V]
  const EposDriveModel& drive() const { return drive_; }

  double sample_time() const override { return ts_; }
  const SrparPlatform& platform() const override { return platform_; }

 private:
  struct Discrete {
    Eigen::Matrix<double, kStates, kStates> ad;
    Eigen::Matrix<double, kStates, 2> bd;
  };
  struct ModeData {
    Discrete powered;  // winding driven by the bridge
    Discrete open;     // bridge off: i = 0
  };
  std::int64_t counts() const;

  SrparPlatform platform_;
  double ts_, a_, ks_, jac_, rad_per_count_;
  int substeps_;
  EposDriveModel drive_;
  std::array<ModeData, kNumOperationModes> modes_;
  OperationMode mode_ = OperationMode::kPassive;
  State x_ = State::Zero();
  double max_abs_current_ = 0.0, limited_fraction_ = 0.0, voltage_ = 0.0;
  bool voltage_limited_ = false, setpoint_rate_limited_ = false;  ///< in any tick of the step
};

}  // namespace seactl::hal::sim
