#include "seactl/identification/impedance_fit.h"

#include <Eigen/Dense>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace seactl::identification {

ImpedanceFit fit_impedance(const std::vector<LineResponse>& lines, double min_frequency,
                           double max_frequency, double structure_error) {
  std::vector<const LineResponse*> use;
  for (const LineResponse& l : lines) {
    if (l.frequency >= min_frequency && l.frequency <= max_frequency) use.push_back(&l);
  }
  if (use.size() < 3) throw std::invalid_argument("fit_impedance: needs 3 lines or more");
  // Rows: Re = k - w^2 J, Im = w c, each weighted by 1 / (se (+) structure_error |Z|).
  const auto n = static_cast<Eigen::Index>(use.size());
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(2 * n, 3);
  Eigen::VectorXd b(2 * n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const LineResponse& l = *use[static_cast<std::size_t>(i)];
    const double w = 2.0 * std::numbers::pi * l.frequency;
    const std::complex<double> z = l.response;
    const double s = std::hypot(l.standard_error, structure_error * std::abs(z));
    const double wt = 1.0 / std::max(s, 1e-15);
    a(2 * i, 0) = wt;
    a(2 * i, 1) = -w * w * wt;
    b[2 * i] = z.real() * wt;
    a(2 * i + 1, 2) = w * wt;
    b[2 * i + 1] = z.imag() * wt;
  }
  const Eigen::Vector3d x = a.colPivHouseholderQr().solve(b);
  const Eigen::VectorXd r = a * x - b;
  const double dof = static_cast<double>(2 * n - 3);
  const double chi2 = r.squaredNorm() / std::max(dof, 1.0);
  const Eigen::Matrix3d cov = (a.transpose() * a).inverse() * std::max(1.0, chi2);
  constexpr double kZ95 = 1.959963985;
  ImpedanceFit f;
  f.stiffness = {x[0], kZ95 * std::sqrt(cov(0, 0))};
  f.inertia = {x[1], kZ95 * std::sqrt(cov(1, 1))};
  f.damping = {x[2], kZ95 * std::sqrt(cov(2, 2))};
  f.lines_used = static_cast<int>(n);
  double ss = 0.0;
  for (const LineResponse* l : use) {
    const double w = 2.0 * std::numbers::pi * l->frequency;
    const std::complex<double> model(x[0] - w * w * x[1], w * x[2]);
    ss += std::norm((model - l->response) / l->response);
  }
  f.rms_relative_error = std::sqrt(ss / static_cast<double>(n));
  return f;
}

}  // namespace seactl::identification
