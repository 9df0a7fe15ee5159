#pragma once

#include <optional>

#include "seactl/config/run_config.h"
#include "seactl/control/discrete_filter.h"
#include "seactl/control/impedance_law.h"
#include "seactl/control/mode_detector.h"
#include "seactl/control/rrdmjls_force_controller.h"
#include "seactl/estimation/srpar_estimator.h"

namespace seactl {

/// What the SRPAR's HAL gives the controller each cycle, in SI units.
struct SrparSensorReadings {
  double time = 0.0;               ///< [s] since start
  double motor_angle = 0.0;        ///< encoder [rad]
  double spring_deflection = 0.0;  ///< potentiometer through its calibration [m]
};

/// Everything one cycle decided, for the HAL and for telemetry.
struct SrparControlOutput {
  double command = 0.0;          ///< motor velocity to the drive [rad/s]
  double force_reference = 0.0;  ///< F_d [N]
  double desired_angle = 0.0;    ///< phi_l^d [rad] (impedance)
  double desired_velocity = 0.0;
  SrparEstimate estimate;
  OperationMode mode = OperationMode::kFixed;
  bool mode_changed = false;
  bool command_limited = false;    ///< the force law hit M_u
  bool reference_limited = false;  ///< the impedance law hit the URDF effort limit
};

/// The SRPAR controller of one cycle, Fig. 3/4 of the paper: estimate -> mode detector (Eqs.
/// 37-38) -> outer law (force reference, or impedance Eq. 22) -> force law (RR-DMJLS Eq. 46 or
/// the H-infinity filter) -> command. A plain object: no I/O, no clock, and step() allocates
/// nothing; everything is sized in the constructor.
class SrparController {
 public:
  SrparController(const config::SrparRig& rig, const config::ControllerSpec& spec);

  void reset();
  const SrparControlOutput& step(const SrparSensorReadings& in);
  const SrparControlOutput& output() const { return out_; }

 private:
  config::ControllerSpec spec_;
  bool open_loop_, use_detector_;
  double ts_;
  SrparEstimator estimator_;
  ModeDetector detector_;
  std::optional<ImpedanceLaw> impedance_;
  std::optional<RrDmjlsForceController> rrdmjls_;
  std::optional<DiscreteFilter> hinf_;
  SrparControlOutput out_;
};

}  // namespace seactl
