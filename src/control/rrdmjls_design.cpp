#include "seactl/control/rrdmjls_design.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>
#include <stdexcept>

namespace seactl {
namespace {

std::string dims(const Eigen::MatrixXd& m) {
  return std::to_string(m.rows()) + "x" + std::to_string(m.cols());
}

bool positive_definite(const Eigen::MatrixXd& m) {
  if (m.rows() != m.cols() || !m.isApprox(m.transpose(), 1e-12)) return false;
  const Eigen::LLT<Eigen::MatrixXd> llt(m);
  return llt.info() == Eigen::Success;
}

}  // namespace

std::string validate_rrdmjls(const RrDmjlsProblem& pr) {
  if (pr.modes.empty()) return "no modes";
  const auto s = static_cast<Eigen::Index>(pr.modes.size());
  if (pr.transition.rows() != s || pr.transition.cols() != s) {
    return "transition matrix is " + dims(pr.transition) + ", expected " + std::to_string(s) + "x" +
           std::to_string(s);
  }
  for (Eigen::Index i = 0; i < s; ++i) {
    if ((pr.transition.row(i).array() < 0.0).any() ||
        std::abs(pr.transition.row(i).sum() - 1.0) > 1e-9) {
      return "transition matrix row " + std::to_string(i + 1) + " is not a probability row";
    }
  }
  if (!(pr.mu > 0.0)) return "mu must be positive";
  if (!(pr.tolerance > 0.0) || pr.max_iterations < 1) return "tolerance and iterations";
  const Eigen::Index n = pr.modes[0].f.rows();
  const Eigen::Index m = pr.modes[0].b.cols();
  for (std::size_t i = 0; i < pr.modes.size(); ++i) {
    const RrDmjlsMode& md = pr.modes[i];
    const std::string w = "mode " + std::to_string(i + 1) + ": ";
    const Eigen::Index l = md.e_f.rows();
    if (md.f.rows() != n || md.f.cols() != n) return w + "F is " + dims(md.f);
    if (md.b.rows() != n || md.b.cols() != m) return w + "B is " + dims(md.b);
    if (md.h.rows() != n || md.h.cols() < 1) return w + "H is " + dims(md.h);
    if (md.e_f.cols() != n || l < 1) return w + "E_F is " + dims(md.e_f);
    if (md.e_b.rows() != l || md.e_b.cols() != m) return w + "E_B is " + dims(md.e_b);
    if (!positive_definite(md.q)) return w + "Q must be symmetric positive definite";
    if (!positive_definite(md.r)) return w + "R must be symmetric positive definite";
    if (!positive_definite(md.p_terminal)) return w + "P(N) must be symmetric positive definite";
    if (!md.f.allFinite() || !md.b.allFinite() || !md.h.allFinite() || !md.e_f.allFinite() ||
        !md.e_b.allFinite()) {
      return w + "non-finite entries";
    }
    const double bound = pr.mu * (md.h.transpose() * md.h).operatorNorm();
    if (!(pr.lambda > bound)) {
      return w + "lambda = " + std::to_string(pr.lambda) +
             " must exceed ||mu H^T H|| = " + std::to_string(bound) + " (Eq. 44)";
    }
  }
  return "";
}

RrDmjlsStep rrdmjls_step(const RrDmjlsMode& md, const Eigen::MatrixXd& psi, double mu,
                         double lambda) {
  const Eigen::Index n = md.f.rows();
  const Eigen::Index m = md.b.cols();
  const Eigen::Index l = md.e_f.rows();
  const Eigen::Index nl = n + l;
  // Auxiliary matrices of Eq. 44. B-hat is [B; E_B] (printed [B; B]; see the README on the errata).
  Eigen::MatrixXd w = Eigen::MatrixXd::Zero(nl, nl);
  w.topLeftCorner(n, n) = Eigen::MatrixXd::Identity(n, n) / mu - md.h * md.h.transpose() / lambda;
  w.bottomRightCorner(l, l) = Eigen::MatrixXd::Identity(l, l) / lambda;
  Eigen::MatrixXd i_hat = Eigen::MatrixXd::Zero(nl, n);
  i_hat.topRows(n).setIdentity();
  Eigen::MatrixXd b_hat(nl, m);
  b_hat << md.b, md.e_b;
  Eigen::MatrixXd f_hat(nl, n);
  f_hat << md.f, md.e_f;

  // The middle block matrix of Eq. 43 (its "^T" read as "^-1"), block sizes
  // [n, m, n, n+l, n, m].
  const Eigen::Index o1 = n, o2 = o1 + m, o3 = o2 + n, o4 = o3 + nl, o5 = o4 + n, size = o5 + m;
  Eigen::MatrixXd big = Eigen::MatrixXd::Zero(size, size);
  big.block(0, 0, n, n) = psi.inverse();
  big.block(0, o4, n, n).setIdentity();
  big.block(o1, o1, m, m) = md.r.inverse();
  big.block(o1, o5, m, m).setIdentity();
  big.block(o2, o2, n, n) = md.q.inverse();
  big.block(o3, o3, nl, nl) = w;
  big.block(o3, o4, nl, n) = i_hat;
  big.block(o3, o5, nl, m) = -b_hat;
  big.block(o4, 0, n, n).setIdentity();
  big.block(o4, o3, n, nl) = i_hat.transpose();
  big.block(o5, o1, m, m).setIdentity();
  big.block(o5, o3, m, nl) = -b_hat.transpose();

  // Left factor (its transpose) and right factor of Eq. 43.
  Eigen::MatrixXd left = Eigen::MatrixXd::Zero(size, n + m + n);
  left.block(o2, n + m, n, n) = -Eigen::MatrixXd::Identity(n, n);
  left.block(o3, n + m, nl, n) = f_hat;
  left.block(o4, 0, n, n).setIdentity();
  left.block(o5, n, m, m).setIdentity();
  Eigen::MatrixXd right = Eigen::MatrixXd::Zero(size, n);
  right.block(o2, 0, n, n) = -Eigen::MatrixXd::Identity(n, n);
  right.block(o3, 0, nl, n) = f_hat;

  const Eigen::MatrixXd solved = big.fullPivLu().solve(right);
  const Eigen::MatrixXd lkp = left.transpose() * solved;
  RrDmjlsStep out;
  out.l = lkp.topRows(n);
  out.k = lkp.middleRows(n, m);
  const Eigen::MatrixXd p = lkp.bottomRows(n);
  out.p = 0.5 * (p + p.transpose());  // symmetric in exact arithmetic
  return out;
}

RrDmjlsSolution solve_rrdmjls(const RrDmjlsProblem& pr) {
  const std::string problem = validate_rrdmjls(pr);
  if (!problem.empty()) throw std::invalid_argument("RR-DMJLS problem: " + problem);
  const std::size_t s = pr.modes.size();
  RrDmjlsSolution sol;
  sol.p.resize(s);
  sol.k.resize(s);
  sol.l.resize(s);
  for (std::size_t i = 0; i < s; ++i) sol.p[i] = pr.modes[i].p_terminal;
  for (int it = 1; it <= pr.max_iterations; ++it) {
    std::vector<Eigen::MatrixXd> next(s);
    double change = 0.0;
    for (std::size_t i = 0; i < s; ++i) {
      Eigen::MatrixXd psi = Eigen::MatrixXd::Zero(sol.p[0].rows(), sol.p[0].cols());
      for (std::size_t j = 0; j < s; ++j) {
        psi += pr.transition(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) * sol.p[j];
      }
      RrDmjlsStep st = rrdmjls_step(pr.modes[i], psi, pr.mu, pr.lambda);
      change = std::max(change, (st.p - sol.p[i]).norm() / st.p.norm());
      next[i] = std::move(st.p);
      sol.k[i] = std::move(st.k);
      sol.l[i] = std::move(st.l);
    }
    sol.p = std::move(next);
    sol.iterations = it;
    sol.final_change = change;
    if (change < pr.tolerance) {
      sol.converged = true;
      break;
    }
  }
  return sol;
}

}  // namespace seactl
