#pragma once

#include <filesystem>
#include <numbers>
#include <string>

namespace seactl {

/// EPOS velocity-mode drive as the SRPAR uses it: the inner velocity PI of Eq. 3.
struct EposVelocityLoop {
  double kp = 0.0;  ///< K_p [A/(rad/s)], Table 1
  double ki = 0.0;  ///< K_i [A/rad], Table 1 (read as 1.23 A/(rad ms), see platform.yaml)
  double current_limit = 0.0;            ///< |i_m| limit [A]
  double max_speed = 0.0;                ///< motor speed limit [rad/s] (5,000 rpm)
  double quick_stop_deceleration = 0.0;  ///< ramp of the quick-stop [rad/s^2]
  /// Profile velocity mode's acceleration and deceleration (0x6083/0x6084) [rad/s^2]: the ramp
  /// the drive puts on every new velocity set-point (EPOS2, PVM; CSV has none).
  double profile_acceleration = 0.0;
};

/// The motor's winding, from its data sheet: what the rig-like simulation of the drive needs.
struct MotorWinding {
  double resistance = 0.0;             ///< R, terminal resistance [ohm]
  double inductance = 0.0;             ///< L, terminal inductance [H]
  double rated_current = 0.0;          ///< max continuous current [A] (the I2t fold-back level)
  double thermal_time_constant = 0.0;  ///< of the winding [s]
};

/// The drive's own current and velocity loops as a real EPOS runs them (not Table 1's
/// idealization): sampled at their own rates, on the encoder's counts, with the supply limit.
struct RigDriveLoops {
  double supply_voltage = 0.0;      ///< [V]
  double current_loop_rate = 0.0;   ///< [Hz], a whole multiple of the velocity loop's
  double velocity_loop_rate = 0.0;  ///< [Hz], a whole multiple of the control loop's
  double current_kp = 0.0;          ///< [V/A]
  double current_ki = 0.0;          ///< [V/(A s)]
  double velocity_kp = 0.0;         ///< [A/(rad/s)]
  double velocity_ki = 0.0;         ///< [A/rad]
  double velocity_filter = 0.0;     ///< cut-off of the measured velocity's low-pass [Hz]
};

/// Incremental motor encoder.
struct EncoderSpec {
  long long counts_per_rev = 0;  ///< quadrature counts per motor revolution
};

/// Logarithmic slide potentiometer between the springs (Sec. 2: it measures spring deflection).
/// Taper: V/V_s = (b^u - 1)/(b - 1), u = 1/2 + deflection/travel in [0, 1].
struct PotentiometerSpec {
  double supply_voltage = 0.0;  ///< V_s [V]
  double travel = 0.0;          ///< full mechanical travel [m], centred at zero deflection
  double taper_base = 0.0;      ///< b [-] (> 1; b -> 1 is a linear pot)
  long long adc_bits = 0;       ///< ADC resolution over [0, V_s]
};

/// The SRPAR platform: Table 1 of Jutinico et al. 2017, SI units throughout.
struct SrparPlatform {
  std::string name;
  double sample_time = 0.0;  ///< T_s [s]

  // Transmission (Sec. 2.1.1).
  double pulley_ratio = 0.0;    ///< N_p [-]
  double screw_lead = 0.0;      ///< l [m]
  double jacobian = 0.0;        ///< J = l_1 [m/rad], Eq. 6 linearised
  double nut_mass = 0.0;        ///< M_t [kg]
  double nut_damping = 0.0;     ///< B_t [N s/m]
  double pulley_inertia = 0.0;  ///< J_p [kg m^2]
  double pulley_damping = 0.0;  ///< C_p [N m s/rad]

  // Motor (Maxon RE 40).
  double motor_inertia = 0.0;    ///< J_m [kg m^2]
  double motor_damping = 0.0;    ///< C_m [N m s/rad]
  double torque_constant = 0.0;  ///< K_t [N m/A]

  double spring_stiffness = 0.0;  ///< K_s [N/m] (pair of springs)
  double platform_inertia = 0.0;  ///< J_plat [kg m^2]
  double platform_damping = 0.0;  ///< C_plat [N m s/rad]

  MotorWinding winding;
  EposVelocityLoop drive;   ///< Table 1's velocity PI (the paper's idealized drive)
  RigDriveLoops rig_drive;  ///< the drive's loops as the rig runs them
  EncoderSpec motor_encoder;
  PotentiometerSpec spring_potentiometer;

  std::filesystem::path urdf_file;
  std::string ankle_joint;
  std::string foot_link;

  // Derived quantities (Eq. 2).
  double rho() const { return 2.0 * std::numbers::pi / screw_lead; }  ///< rotation per metre
  /// Motor angle per metre of nut travel, phi_m = rho N_p X_w.
  double motor_to_nut() const { return rho() * pulley_ratio; }
  /// M_meq = M_t + rho^2 (J_p + N_p^2 J_m), Eq. 2 [kg].
  double m_meq() const {
    return nut_mass +
           rho() * rho() * (pulley_inertia + pulley_ratio * pulley_ratio * motor_inertia);
  }
  /// B_meq = B_t + rho^2 (C_p + N_p^2 C_m), Eq. 2 [N s/m].
  double b_meq() const {
    return nut_damping +
           rho() * rho() * (pulley_damping + pulley_ratio * pulley_ratio * motor_damping);
  }
};

}  // namespace seactl
