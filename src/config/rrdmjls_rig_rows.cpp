#include "seactl/config/rrdmjls_rig_rows.h"

#include "seactl/control/steady_state_kalman.h"

namespace seactl::config {

std::vector<Eigen::MatrixXd> rig_kalman_gains(const RrDmjlsDesign& d, bool& converged) {
  std::vector<Eigen::MatrixXd> out;
  converged = true;
  for (const SrparRigEstimatorModel& e : d.rig.estimator) {
    const Eigen::Matrix4d w =
        d.rig.process_noise + e.b_noise * e.b_noise.transpose() * d.rig.process_noise_velocity;
    const SteadyStateKalman kf = steady_state_kalman(e.a, e.c, w, d.rig.measurement_noise);
    converged = converged && kf.converged;
    out.push_back(kf.l);
  }
  return out;
}

RrDmjlsRigRows rig_rows(const RrDmjlsDesign& d, const RrDmjlsSolution& sol,
                        const std::vector<Eigen::MatrixXd>& kalman) {
  RrDmjlsRigRows rows;
  rows.delay = d.rig.delay();
  rows.velocity_source_gain = d.rig.velocity_source_gain;
  if (d.rig.drive) {
    rows.drive_states = 2;
    rows.drive_a = d.rig.estimator.front().drive_a;
    rows.drive_b = d.rig.estimator.front().drive_b;
  }
  rows.compensation = d.rig.compensation;
  for (std::size_t i = 0; i < d.rig.estimator.size(); ++i) {
    RrDmjlsRigRows::Mode& m = rows.modes[i];
    const Eigen::RowVectorXd k = sol.k[i].row(0) + d.rig.u_s[i];
    for (Eigen::Index j = 0; j < k.size(); ++j) m.k[static_cast<std::size_t>(j)] = k(j);
    m.a = d.rig.estimator[i].a;
    m.b = d.rig.estimator[i].b;
    m.c = d.rig.estimator[i].c;
    m.a_v = d.rig.estimator[i].a_v;
    m.l = kalman[i];
  }
  return rows;
}

}  // namespace seactl::config
