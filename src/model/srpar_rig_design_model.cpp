#include "seactl/model/srpar_rig_design_model.h"

#include <Eigen/SVD>

#include "seactl/model/linear_discretization.h"

namespace seactl {

SrparRigRegulatorModel srpar_rig_regulator_model(const SrparPlatform& p,
                                                 const AnkleImpedance& ankle,
                                                 const SrparRigModelSpec& spec,
                                                 const SrparRigParameterScale& s) {
  const double ks = p.spring_stiffness * s.spring_stiffness;
  const double jac = p.jacobian;
  const double jl = (p.platform_inertia + ankle.inertia) * s.load_inertia;
  const double cl = (p.platform_damping + ankle.damping) * s.load_damping;
  const double a = ks / p.motor_to_nut();
  // The load-side part of the spring-force rate, with d = 0 (it is the estimator's business):
  //   ds_l = -C_l/J_l s_l - K_s J^2/J_l F_s,   dF_s = s_l + a w_m.
  Eigen::Matrix2d ac;
  ac << -cl / jl, -ks * jac * jac / jl, 1.0, 0.0;
  Eigen::Vector2d bc(0.0, a * s.drive_gain);
  const DiscreteLinearSystem z = zoh_discretize(ac, bc, p.sample_time);
  const int d = spec.delay_samples;
  const int n = 3 + d;
  SrparRigRegulatorModel m;
  m.f = Eigen::MatrixXd::Zero(n, n);
  m.b = Eigen::MatrixXd::Zero(n, 1);
  m.f.topLeftCorner(2, 2) = z.ad;
  m.f(2, 1) = -p.sample_time;  // x_int += T_s (F_d - F_s) = -T_s e_F
  m.f(2, 2) = 1.0;
  if (d == 0) {
    m.b.topRows(2) = z.bd;
  } else {
    m.f.block(0, 2 + d, 2, 1) = z.bd;  // the plant sees z_D
    m.b(3, 0) = 1.0;                   // z_1 <- u_k
    for (int j = 1; j < d; ++j) m.f(3 + j, 2 + j) = 1.0;
  }
  // u_s = -s_l / a with the nominal a (what the runtime computes), riding with the command
  // through the delay like the rest of the feedback.
  m.u_s = Eigen::RowVectorXd::Zero(n);
  m.u_s(0) = -p.motor_to_nut() / p.spring_stiffness;
  m.f_closed = m.f + m.b * m.u_s;
  return m;
}

SrparRigEstimatorModel srpar_rig_estimator_model(const SrparPlatform& p,
                                                 const AnkleImpedance& ankle) {
  const double ks = p.spring_stiffness;
  const double jac = p.jacobian;
  const double jl = p.platform_inertia + ankle.inertia;
  const double cl = p.platform_damping + ankle.damping;
  const double rn = p.motor_to_nut();
  Eigen::Matrix4d ac = Eigen::Matrix4d::Zero();
  ac(0, 0) = -cl / jl;
  ac(0, 1) = -ks * jac * jac / jl;
  ac(0, 3) = ks * jac / jl;  // s_l = -K_s J w_l and J_l dw_l = ... - d
  ac(1, 0) = 1.0;
  ac(2, 0) = -1.0 / (ks * jac);
  Eigen::Vector4d bc(0.0, ks / rn, 0.0, 0.0);
  const DiscreteLinearSystem z = zoh_discretize(ac, bc, p.sample_time);
  SrparRigEstimatorModel m;
  m.a = z.ad;
  m.b = z.bd;
  m.c << 0.0, 1.0, 0.0, 0.0, 0.0, rn / ks, rn * jac, 0.0;
  return m;
}

SrparRigUncertainty srpar_rig_uncertainty(const SrparPlatform& p, const AnkleImpedance& ankle,
                                          const SrparRigModelSpec& spec,
                                          const SrparRigParameterRanges& r) {
  const SrparRigRegulatorModel nominal = srpar_rig_regulator_model(p, ankle, spec);
  const Eigen::Index n = nominal.f.rows();
  std::vector<Eigen::MatrixXd> hs, es;
  auto add = [&](double SrparRigParameterScale::*field, double half_range) {
    if (!(half_range > 0.0)) return;
    SrparRigParameterScale hi, lo;
    hi.*field = 1.0 + half_range;
    lo.*field = 1.0 - half_range;
    const SrparRigRegulatorModel mh = srpar_rig_regulator_model(p, ankle, spec, hi);
    const SrparRigRegulatorModel ml = srpar_rig_regulator_model(p, ankle, spec, lo);
    Eigen::MatrixXd delta(n, n + 1);
    delta << 0.5 * (mh.f_closed - ml.f_closed), 0.5 * (mh.b - ml.b);
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(delta, Eigen::ComputeThinU | Eigen::ComputeThinV);
    const Eigen::VectorXd sv = svd.singularValues();
    for (Eigen::Index i = 0; i < sv.size(); ++i) {
      if (!(sv(i) > 1e-12 * sv(0))) break;
      const double root = std::sqrt(sv(i));
      hs.push_back(svd.matrixU().col(i) * root);
      es.push_back(root * svd.matrixV().col(i).transpose());
    }
  };
  add(&SrparRigParameterScale::spring_stiffness, r.spring_stiffness);
  add(&SrparRigParameterScale::load_inertia, r.load_inertia);
  add(&SrparRigParameterScale::load_damping, r.load_damping);
  add(&SrparRigParameterScale::drive_gain, r.drive_gain);
  SrparRigUncertainty u;
  const auto t = static_cast<Eigen::Index>(hs.size());
  u.h = Eigen::MatrixXd::Zero(n, std::max<Eigen::Index>(t, 1));
  u.e_f = Eigen::MatrixXd::Zero(std::max<Eigen::Index>(t, 1), n);
  u.e_b = Eigen::MatrixXd::Zero(std::max<Eigen::Index>(t, 1), 1);
  for (Eigen::Index i = 0; i < t; ++i) {
    u.h.col(i) = hs[static_cast<std::size_t>(i)];
    u.e_f.row(i) = es[static_cast<std::size_t>(i)].leftCols(n);
    u.e_b(i, 0) = es[static_cast<std::size_t>(i)](0, n);
  }
  return u;
}

}  // namespace seactl
