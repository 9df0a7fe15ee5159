#pragma once

#include <Eigen/Core>

#include "seactl/model/srpar_transfer_function.h"

namespace seactl::hal::sim {

/// The mechanical rows of the SRPAR's state equation, common to both drive models: with
/// x = [X_w, V_w, X_l, V_l, ...] and the patient torque tau_h as input column 1,
///   M_meq dV_w = ... - B_meq V_w - K_s (X_w - X_l)       (Eqs. 1-3; the drive adds its force)
///   M_l   dV_l = K_s (X_w - X_l) - tau_h / J - B_l V_l - K_l X_l   (Eqs. 7-8).
template <int States, int Inputs>
void fill_srpar_mechanics(const SrparLumpedModel& lm, Eigen::Matrix<double, States, States>& a,
                          Eigen::Matrix<double, States, Inputs>& b) {
  static_assert(States >= 4 && Inputs >= 2);
  a(0, 1) = 1.0;
  a(1, 0) = -lm.ks / lm.m_meq;
  a(1, 1) = -lm.b_meq / lm.m_meq;
  a(1, 2) = lm.ks / lm.m_meq;
  a(2, 3) = 1.0;
  a(3, 0) = lm.ks / lm.m_l;
  a(3, 2) = -(lm.ks + lm.k_l) / lm.m_l;
  a(3, 3) = -lm.b_l / lm.m_l;
  b(3, 1) = -1.0 / (lm.jac * lm.m_l);
}

}  // namespace seactl::hal::sim
