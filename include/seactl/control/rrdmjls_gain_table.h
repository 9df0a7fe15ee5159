#pragma once

#include <Eigen/Core>
#include <array>
#include <string>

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
  double velocity_source_gain = 0.0;  ///< a = K_s / (rho N_p) [N/rad], of u_r = dF_d/dt / a
  double delayed_radius = 0.0;        ///< mean-square radius with one more sample of delay
  const Mode& mode(OperationMode m) const { return modes[mode_index(m)]; }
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
