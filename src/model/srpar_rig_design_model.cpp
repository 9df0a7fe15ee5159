#include "seactl/model/srpar_rig_design_model.h"

#include <Eigen/SVD>
#include <numbers>

#include "seactl/model/linear_discretization.h"

namespace seactl {

namespace {

/// The drive lag's continuous model: v' = A v + B u, w_m = v_1 (unit gain).
void drive_lag(const SrparDriveLag& d, Eigen::Matrix2d& a, Eigen::Vector2d& b) {
  const double wn = 2.0 * std::numbers::pi * d.natural_frequency;
  a << 0.0, 1.0, -wn * wn, -2.0 * d.damping * wn;
  b << 0.0, wn * wn;
}

}  // namespace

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
  //   ds_l = -C_l/J_l s_l - K_s J^2/J_l F_s,   dF_s = s_l + a w_m;
  // w_m = g u (a velocity source) or g v_1 (the drive's lag, discretized with the load).
  const int nd = spec.drive_states();
  const int nc = 2 + nd;
  Eigen::MatrixXd ac = Eigen::MatrixXd::Zero(nc, nc);
  Eigen::VectorXd bc = Eigen::VectorXd::Zero(nc);
  ac(0, 0) = -cl / jl;
  ac(0, 1) = -ks * jac * jac / jl;
  ac(1, 0) = 1.0;
  if (spec.drive) {
    Eigen::Matrix2d ad;
    Eigen::Vector2d bd;
    drive_lag(*spec.drive, ad, bd);
    ac(1, 2) = a * s.drive_gain;
    ac.block(2, 2, 2, 2) = ad;
    bc(2) = bd(0);  // element-wise: GCC 12 misreads a fixed-size block store here
    bc(3) = bd(1);
  } else {
    bc(1) = a * s.drive_gain;
  }
  const DiscreteLinearSystem z = zoh_discretize(ac, bc, p.sample_time);
  const int d = spec.delay_samples;
  const int n = 3 + d + nd;
  const int iv = 3 + d;  // the lag's states in x
  // x's index of each continuous state: s_l, e_F, then v_1, v_2.
  const auto at = [&](int i) { return i < 2 ? i : iv + (i - 2); };
  SrparRigRegulatorModel m;
  m.f = Eigen::MatrixXd::Zero(n, n);
  m.b = Eigen::MatrixXd::Zero(n, 1);
  for (int i = 0; i < nc; ++i) {
    for (int j = 0; j < nc; ++j) m.f(at(i), at(j)) = z.ad(i, j);
  }
  m.f(2, 1) = -p.sample_time;  // x_int += T_s (F_d - F_s) = -T_s e_F
  m.f(2, 2) = 1.0;
  if (d == 0) {
    for (int i = 0; i < nc; ++i) m.b(at(i), 0) = z.bd(i, 0);
  } else {
    for (int i = 0; i < nc; ++i) m.f(at(i), 2 + d) = z.bd(i, 0);  // the plant sees z_D
    m.b(3, 0) = 1.0;                                              // z_1 <- u_k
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
                                                 const AnkleImpedance& ankle,
                                                 const std::optional<SrparDriveLag>& drive) {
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
  const Eigen::Vector4d bc(0.0, ks / rn, 0.0, 0.0);
  const DiscreteLinearSystem z = zoh_discretize(ac, bc, p.sample_time);
  SrparRigEstimatorModel m;
  m.b_noise = z.bd;
  m.c << 0.0, 1.0, 0.0, 0.0, 0.0, rn / ks, rn * jac, 0.0;
  if (!drive) {
    m.a = z.ad;
    m.b = z.bd;
    return m;
  }
  // The load and the lag together, [x_e, v], input u: exact ZOH of the cascade.
  Eigen::Matrix2d ad;
  Eigen::Vector2d bd;
  drive_lag(*drive, ad, bd);
  Eigen::MatrixXd a6 = Eigen::MatrixXd::Zero(6, 6);
  Eigen::VectorXd b6 = Eigen::VectorXd::Zero(6);
  a6.topLeftCorner(4, 4) = ac;
  a6.block(0, 4, 4, 1) = bc;  // w_m = v_1
  a6.bottomRightCorner(2, 2) = ad;
  b6(4) = bd(0);
  b6(5) = bd(1);
  const DiscreteLinearSystem z6 = zoh_discretize(a6, b6, p.sample_time);
  m.a = z6.ad.topLeftCorner(4, 4);
  m.a_v = z6.ad.topRightCorner(4, 2);
  m.b = z6.bd.topRows(4);
  m.drive_a = z6.ad.bottomRightCorner(2, 2);
  m.drive_b = z6.bd.bottomRows(2);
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
