#include "seactl/control/mjls_stability.h"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <stdexcept>
#include <unsupported/Eigen/KroneckerProduct>

namespace seactl {
namespace {

double spectral_radius(const Eigen::MatrixXd& m) {
  if (m.size() == 0) return 0.0;
  const Eigen::EigenSolver<Eigen::MatrixXd> es(m, false);
  return es.eigenvalues().cwiseAbs().maxCoeff();
}

}  // namespace

Eigen::MatrixXd common_uncontrollable_invariants(const std::vector<Eigen::MatrixXd>& f,
                                                 const std::vector<Eigen::MatrixXd>& b,
                                                 double tolerance) {
  if (f.empty() || f.size() != b.size()) throw std::invalid_argument("invariants: F, B per mode");
  const Eigen::Index n = f[0].rows();
  Eigen::Index cols = 0;
  for (std::size_t i = 0; i < f.size(); ++i) cols += n + b[i].cols();
  // v^T G = 0 with G = [F_1 - I, B_1, F_2 - I, B_2, ...]: the null space of G^T.
  Eigen::MatrixXd g(n, cols);
  Eigen::Index c = 0;
  for (std::size_t i = 0; i < f.size(); ++i) {
    g.middleCols(c, n) = f[i] - Eigen::MatrixXd::Identity(n, n);
    c += n;
    g.middleCols(c, b[i].cols()) = b[i];
    c += b[i].cols();
  }
  // Equilibrate the rows (a diagonal change of state coordinates, x = D^-1 x'): the SRPAR's
  // states differ by eight decades in scale. v^T G = 0 iff (D^-1 v)^T (D G) = 0.
  Eigen::VectorXd d(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double nrm = g.row(i).norm();
    d(i) = nrm > 0.0 ? 1.0 / nrm : 1.0;
  }
  const Eigen::MatrixXd gs = d.asDiagonal() * g;
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(gs.transpose(), Eigen::ComputeFullV);
  const Eigen::VectorXd sv = svd.singularValues();
  const double scale = sv.size() > 0 ? sv(0) : 1.0;
  std::vector<Eigen::Index> null;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double s = i < sv.size() ? sv(i) : 0.0;
    if (s < tolerance * scale) null.push_back(i);
  }
  Eigen::MatrixXd basis(n, static_cast<Eigen::Index>(null.size()));
  for (std::size_t j = 0; j < null.size(); ++j) {
    basis.col(static_cast<Eigen::Index>(j)) =
        (d.asDiagonal() * svd.matrixV().col(null[j])).normalized();
  }
  return basis;
}

Eigen::MatrixXd reduction_basis(const Eigen::MatrixXd& invariants) {
  const Eigen::Index n = invariants.rows();
  const Eigen::Index r = invariants.cols();
  if (r == 0) return Eigen::MatrixXd::Identity(n, n);
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(invariants, Eigen::ComputeFullU);
  return svd.matrixU().rightCols(n - r).transpose();
}

double mean_square_spectral_radius(const std::vector<Eigen::MatrixXd>& a,
                                   const Eigen::MatrixXd& transition) {
  const auto s = static_cast<Eigen::Index>(a.size());
  if (s == 0 || transition.rows() != s || transition.cols() != s) {
    throw std::invalid_argument("mean_square_spectral_radius: one A per mode");
  }
  const Eigen::Index n = a[0].rows();
  const Eigen::Index n2 = n * n;
  Eigen::MatrixXd op = Eigen::MatrixXd::Zero(s * n2, s * n2);
  for (Eigen::Index i = 0; i < s; ++i) {
    const Eigen::MatrixXd kron =
        Eigen::kroneckerProduct(a[static_cast<std::size_t>(i)], a[static_cast<std::size_t>(i)]);
    for (Eigen::Index j = 0; j < s; ++j) {
      op.block(j * n2, i * n2, n2, n2) = transition(i, j) * kron;
    }
  }
  return spectral_radius(op);
}

MjlsStabilityReport closed_loop_mean_square_stability(const std::vector<Eigen::MatrixXd>& f,
                                                      const std::vector<Eigen::MatrixXd>& b,
                                                      const std::vector<Eigen::MatrixXd>& k,
                                                      const Eigen::MatrixXd& transition) {
  std::vector<Eigen::MatrixXd> cl(f.size()), reduced(f.size());
  for (std::size_t i = 0; i < f.size(); ++i) cl[i] = f[i] + b[i] * k[i];
  const Eigen::MatrixXd inv = common_uncontrollable_invariants(f, b);
  const Eigen::MatrixXd v = reduction_basis(inv);
  MjlsStabilityReport rep;
  rep.removed_states = static_cast<int>(inv.cols());
  for (std::size_t i = 0; i < f.size(); ++i) {
    reduced[i] = v * cl[i] * v.transpose();
    rep.mode_radii.push_back(spectral_radius(reduced[i]));
  }
  rep.full_radius = mean_square_spectral_radius(cl, transition);
  rep.reduced_radius = mean_square_spectral_radius(reduced, transition);
  return rep;
}

MjlsStabilityReport closed_loop_mean_square_stability(const RrDmjlsProblem& problem,
                                                      const std::vector<Eigen::MatrixXd>& k) {
  std::vector<Eigen::MatrixXd> f, b;
  for (const RrDmjlsMode& m : problem.modes) {
    f.push_back(m.f);
    b.push_back(m.b);
  }
  return closed_loop_mean_square_stability(f, b, k, problem.transition);
}

}  // namespace seactl
