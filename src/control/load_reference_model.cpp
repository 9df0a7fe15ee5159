#include "seactl/control/load_reference_model.h"

#include <stdexcept>

#include "seactl/model/linear_discretization.h"

namespace seactl {

LoadReferenceModel::LoadReferenceModel(const LoadReferenceModelParams& p)
    : rate_per_velocity_(-p.spring_stiffness * p.jacobian), preview_(p.preview) {
  if (p.preview < 0 || p.preview > kMaxPreview) {
    throw std::invalid_argument("LoadReferenceModel: preview must be 0.." +
                                std::to_string(kMaxPreview) + " samples");
  }
  for (OperationMode m : kAllOperationModes) {
    const AnkleImpedance& h = p.ankle[mode_index(m)];
    const double inertia = p.platform_inertia + h.inertia;
    const double damping = p.platform_damping + h.damping;
    if (!(inertia > 0.0) || !(damping >= 0.0) || !(h.stiffness >= 0.0)) {
      throw std::invalid_argument("LoadReferenceModel: the load needs J_l > 0, C_l, K_h >= 0");
    }
    Eigen::Matrix2d a;
    a << 0.0, 1.0, -h.stiffness / inertia, -damping / inertia;
    Eigen::Vector2d b(0.0, p.jacobian / inertia);  // input F_d [N]: torque J F_d
    const DiscreteLinearSystem d = zoh_discretize(a, b, p.sample_time);
    a_[mode_index(m)] = d.ad;
    b_[mode_index(m)] = d.bd;
  }
}

void LoadReferenceModel::reset() {
  x_.setZero();
  history_.fill(0.0);
}

void LoadReferenceModel::step(double force_ahead, OperationMode mode) {
  const std::size_t i = mode_index(mode);
  x_ = a_[i] * x_ + b_[i] * force_ahead;
  for (std::size_t j = history_.size() - 1; j > 0; --j) history_[j] = history_[j - 1];
  history_[0] = rate_per_velocity_ * x_(1);
}

}  // namespace seactl
