#include "seactl/model/srpar_design_model.h"

namespace seactl {

SrparContinuousModel srpar_design_model(const SrparPlatform& p, const AnkleImpedance& ankle,
                                        SrparDesignReading reading) {
  const double a = p.motor_to_nut();  // rho N_p
  const double jac = p.jacobian;
  const double ks = p.spring_stiffness;
  const double jl = p.platform_inertia + ankle.inertia;
  const double cl = p.platform_damping + ankle.damping;
  const double kh = ankle.stiffness;
  SrparContinuousModel m;
  m.fa.setZero();
  m.ba.setZero();
  m.ga.setZero();
  m.fa(0, 0) = -cl / jl;
  m.fa(0, 1) = -(kh + ks * jac * jac) / jl;
  m.ga(0) = ks * jac / jl;
  m.ba(2) = 1.0;  // d phi_m = w_m
  if (reading == SrparDesignReading::kVelocitySource) {
    m.fa(0, 2) = kh * ks / (a * jl);
    m.fa(1, 0) = 1.0;  // dF_s = s_l + K_s/(rho N_p) w_m
    m.ba(1) = ks / a;
    m.fa(3, 0) = -1.0 / (ks * jac);  // w_l = -s_l / (K_s J)
  } else {
    m.fa(0, 2) = ks / (a * jl);  // as the paper computed it: no K_h
    m.ba(0) = ks * cl / (a * jl);
    m.fa(1, 0) = 1.0;                // dF_s is the state itself
    m.fa(3, 0) = -1.0 / (ks * jac);  // w_l = -(K_s J)^-1 dF_s + (rho N_p J)^-1 w_m, Eq. 21
    m.ba(3) = 1.0 / (a * jac);
  }
  return m;
}

SrparDiscreteModel srpar_discrete_model(const SrparContinuousModel& m, double ts,
                                        SrparDiscretization how) {
  SrparDiscreteModel d;
  Eigen::Matrix<double, 1, 4> ca;
  ca << 0.0, -1.0, 0.0, 0.0;  // C_a of Eq. 24: the integral state integrates r - F_s
  if (how == SrparDiscretization::kExactZohJoint) {
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(5, 5);
    Eigen::MatrixXd b = Eigen::MatrixXd::Zero(5, 1);
    a.topLeftCorner(4, 4) = m.fa;
    a.block(4, 0, 1, 4) = ca;
    b.topRows(4) = m.ba;
    const DiscreteLinearSystem z = zoh_discretize(a, b, ts);
    d.f = z.ad;
    d.b = z.bd;
  } else {
    const DiscreteLinearSystem z = omega_series_discretize(m.fa, m.ba, ts, 10);
    d.f.setZero();
    d.f.topLeftCorner(4, 4) = z.ad;
    d.f.block(4, 0, 1, 4) = ca * ts;
    d.f(4, 4) = 1.0;
    d.b.setZero();
    d.b.topRows(4) = z.bd;
  }
  return d;
}

}  // namespace seactl
