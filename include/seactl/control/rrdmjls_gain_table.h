#pragma once

#include <array>
#include <string>

#include "seactl/model/operation_mode.h"
#include "seactl/model/srpar_design_model.h"

namespace seactl {

/// The precomputed RR-DMJLS gains of the SRPAR, one row per operation mode (Eq. 46, Table 2):
/// u = K_a x_a + K_int x_int over x = [x_1, F_s, phi_m, phi_l, x_int], where x_1 is s_l =
/// -K_s J w_l for the velocity-source reading and dF_s for the paper's.
struct RrDmjlsGainTable {
  static constexpr int kStates = 5;
  std::array<std::array<double, kStates>, kNumOperationModes> gains{};
  SrparDesignReading reading = SrparDesignReading::kVelocitySource;
  std::string inputs_hash;
  double reduced_radius = 0.0;  ///< mean-square spectral radius on the reduced state

  const std::array<double, kStates>& row(OperationMode m) const { return gains[mode_index(m)]; }
};

}  // namespace seactl
