#pragma once

#include <Eigen/Core>
#include <vector>

#include "seactl/control/rrdmjls_design.h"

namespace seactl {

/// Directions v with v^T (F_i - I) = 0 and v^T B_i = 0 in every mode i: combinations of the state
/// that no input and no mode can change. For the SRPAR, phi_l - phi_m/(rho N_p J) + F_s/(K_s J)
/// is one (phi_l is redundant given phi_m and F_s, Eqs. 6 and 10), so every closed loop keeps an
/// eigenvalue at exactly z = 1 whatever the gains. Returns an n x r basis of unit vectors (r >= 0);
/// `tolerance` is relative to the largest singular value after row equilibration.
Eigen::MatrixXd common_uncontrollable_invariants(const std::vector<Eigen::MatrixXd>& f,
                                                 const std::vector<Eigen::MatrixXd>& b,
                                                 double tolerance = 1e-7);

/// Orthonormal rows V spanning the complement of `invariants`: the reduced state is z = V x, and
/// a closed loop A restricted to the invariant subspace {v^T x = 0} is V A V^T.
Eigen::MatrixXd reduction_basis(const Eigen::MatrixXd& invariants);

/// Spectral radius of the second-moment operator of x_{k+1} = A_{theta_k} x_k with the Markov
/// chain p_ij: the block matrix [p_ij (A_i (x) A_i)]_{j,i}. The system is mean-square stable iff
/// it is < 1 (Costa, Fragoso and Marques, Thm. 3.9).
double mean_square_spectral_radius(const std::vector<Eigen::MatrixXd>& a,
                                   const Eigen::MatrixXd& transition);

/// Mean-square stability of a closed loop A_i = F_i + B_i K_i, reported on the full state and on
/// the state reduced by the common uncontrollable invariants.
struct MjlsStabilityReport {
  double full_radius = 0.0;     ///< >= 1 whenever there is an invariant
  double reduced_radius = 0.0;  ///< the meaningful figure
  int removed_states = 0;
  std::vector<double> mode_radii;  ///< spectral radius of each reduced A_i alone
};

MjlsStabilityReport closed_loop_mean_square_stability(const std::vector<Eigen::MatrixXd>& f,
                                                      const std::vector<Eigen::MatrixXd>& b,
                                                      const std::vector<Eigen::MatrixXd>& k,
                                                      const Eigen::MatrixXd& transition);

/// The same for the nominal F_i, B_i of a design problem.
MjlsStabilityReport closed_loop_mean_square_stability(const RrDmjlsProblem& problem,
                                                      const std::vector<Eigen::MatrixXd>& k);

}  // namespace seactl
