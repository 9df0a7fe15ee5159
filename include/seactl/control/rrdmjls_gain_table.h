#pragma once

#include <Eigen/Core>
#include <Eigen/LU>
#include <array>
#include <optional>
#include <string>

#include "seactl/control/drive_lag_compensator.h"
#include "seactl/model/operation_mode.h"
#include "seactl/model/srpar_design_model.h"

namespace seactl {

/// The precomputed RR-DMJLS gains of the SRPAR, one row per operation mode (Eq. 46, Table 2):
/// u = K_a x_a + K_int x_int over x = [x_1, F_s, phi_m, phi_l, x_int], where x_1 is s_l =
/// -K_s J w_l for the velocity-source reading and dF_s for the paper's.
/// The gain rows of the rig design (SrparRigRegulatorModel) and the steady-state Kalman filter
/// of each mode (SrparRigEstimatorModel, steady_state_kalman()), as `seactl design rrdmjls`
/// wrote them for `plant: srpar_rig`. Fixed-size, so that the runtime allocates nothing.
struct RrDmjlsRigRows {
  static constexpr int kMaxDelay = 12;
  static constexpr int kMaxDriveStates = 2;
  static constexpr int kMaxStates = 3 + kMaxDelay + kMaxDriveStates;
  int delay = 0;  ///< D: the command reaches the plant (or the drive's lag) D samples later
  /// The drive's lag after the delay (SrparDriveLag, a design from an identification): 2
  /// states v' = A_d v + B_d u_{k-D}, w_m = v_1; 0: the drive is a pure delay.
  int drive_states = 0;
  Eigen::Matrix2d drive_a = Eigen::Matrix2d::Zero();
  Eigen::Vector2d drive_b = Eigen::Vector2d::Zero();
  struct Mode {
    /// u - u_r = k x, x = [s_l, e_F, x_int, z_1..z_D, v_1..v_drive_states] (v: the lag driven
    /// by z_D)
    std::array<double, kMaxStates> k{};
    Eigen::Matrix4d a = Eigen::Matrix4d::Zero();
    Eigen::Vector4d b = Eigen::Vector4d::Zero();
    Eigen::Matrix<double, 2, 4> c = Eigen::Matrix<double, 2, 4>::Zero();
    Eigen::Matrix<double, 4, 2> l = Eigen::Matrix<double, 4, 2>::Zero();
    /// The filter's prediction takes the lag's states (driven by u_{k-D}) through a_v.
    Eigen::Matrix<double, 4, 2> a_v = Eigen::Matrix<double, 4, 2>::Zero();
  };
  std::array<Mode, kNumOperationModes> modes{};
  /// The command through DriveLagCompensator(measured, target) before it is sent: the drive
  /// measured is made to answer as the target, the drive lag above (a design from an
  /// identification of a drive slower than the design file's). None: sent as computed.
  std::optional<DriveCompensation> compensation;
  double velocity_source_gain = 0.0;  ///< a = K_s / (rho N_p) [N/rad], of u_r = dF_d/dt / a
  double delayed_radius = 0.0;        ///< mean-square radius with one more sample of delay
  const Mode& mode(OperationMode m) const { return modes[mode_index(m)]; }
  /// The drive lag's low-frequency delay [samples]: how much later than u_{k-D} its output,
  /// averaged over a sample as the spring integrates it, follows a slow command (0 without a
  /// lag). For the continuous lag w_n^2 / (s^2 + 2 zeta w_n s + w_n^2) it is 2 zeta / w_n: the
  /// discrete one's group delay at z = 1, T_s C (I - A_d)^-2 B_d / C (I - A_d)^-1 B_d with
  /// C = [1 0], less the half sample by which a sample's mean of v_1 leads v_1 at its end.
  /// The force law feeds a known profile this much earlier than the D samples of the delay.
  double lag_delay_samples() const {
    if (drive_states == 0) return 0.0;
    const Eigen::Matrix2d m = Eigen::Matrix2d::Identity() - drive_a;
    const Eigen::Vector2d g1 = m.partialPivLu().solve(drive_b);
    const Eigen::Vector2d g2 = m.partialPivLu().solve(g1);
    return g2(0) / g1(0) - 0.5;
  }
};

struct RrDmjlsGainTable {
  static constexpr int kStates = 5;
  /// kPaper: the 5-state row of Eq. 46 (`gains`); kRig: RrDmjlsRigRows (`rig`).
  enum class Structure : std::uint8_t { kPaper, kRig };
  Structure structure = Structure::kPaper;
  RrDmjlsRigRows rig;
  std::array<std::array<double, kStates>, kNumOperationModes> gains{};
  SrparDesignReading reading = SrparDesignReading::kVelocitySource;
  std::string inputs_hash;
  double reduced_radius = 0.0;  ///< mean-square spectral radius on the reduced state

  const std::array<double, kStates>& row(OperationMode m) const { return gains[mode_index(m)]; }
};

}  // namespace seactl
