#include "seactl/control/rrdmjls_rig_loop_analysis.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>

#include "seactl/model/linear_discretization.h"

namespace seactl {

RigLoopPrediction predict_rig_loop(const SrparPlatform& p, const AnkleImpedance& ankle,
                                   const RrDmjlsRigRows& rows, OperationMode mode,
                                   const Eigen::Matrix2d& v, int plant_delay, double probe_hz,
                                   const std::optional<SrparDriveLag>& plant_drive) {
  const RrDmjlsRigRows::Mode& m = rows.mode(mode);
  if (rows.delay < 1 || plant_delay < 1) return {};
  const int dc = rows.delay;   // the controller's z chain
  const int dp = plant_delay;  // the plant's command history
  const double ts = p.sample_time;
  const double ks = p.spring_stiffness, jac = p.jacobian, rn = p.motor_to_nut();
  const double jl = p.platform_inertia + ankle.inertia;
  const double cl = p.platform_damping + ankle.damping;
  const double a = rows.velocity_source_gain;
  // Plant [s_l, F_s, phi_l], input w_m; with a drive lag [s_l, F_s, phi_l, v_1, v_2], input
  // u_{k-dp}, w_m = v_1 (ZOH of the cascade).
  const int np = plant_drive ? 5 : 3;
  Eigen::MatrixXd ac = Eigen::MatrixXd::Zero(np, np);
  Eigen::VectorXd bc = Eigen::VectorXd::Zero(np);
  ac.topLeftCorner(3, 3) << -cl / jl, -ks * jac * jac / jl, ks * jac * ankle.stiffness / jl, 1.0,
      0.0, 0.0, -1.0 / (ks * jac), 0.0, 0.0;
  if (plant_drive) {
    const double wn = 2.0 * std::numbers::pi * plant_drive->natural_frequency;
    ac(1, 3) = ks / rn;
    ac(3, 4) = 1.0;
    ac(4, 3) = -wn * wn;
    ac(4, 4) = -2.0 * plant_drive->damping * wn;
    bc(4) = wn * wn;
  } else {
    bc(1) = ks / rn;
  }
  const DiscreteLinearSystem plant = zoh_discretize(ac, bc, ts);
  Eigen::MatrixXd cp = Eigen::MatrixXd::Zero(2, np);
  // y = [F_s, phi_m], phi_m = rho N_p (F_s / K_s + J phi_l): the spring's deflection.
  cp.leftCols(3) << 0.0, 1.0, 0.0, 0.0, rn / ks, rn * jac;

  // Closed-loop state: [p (np), h (dp), xhat- (4), x_int, z (dc), F_d,prev, v_z, v_u] (the
  // controller's two simulations of its lag, rows.drive_states each); inputs [r, n_F, n_phi].
  const int nv = rows.drive_states;
  const int nh = std::max(dp, dc);  // the command history both need
  const int ip = 0, ih = np, ie = ih + nh, ii = ie + 4, iz = ii + 1, ir = iz + dc;
  const int ivz = ir + 1, ivu = ivz + nv, n = ivu + nv;
  // x+ = xhat- + L (C_p p + n - C xhat-): as a map of (state, input).
  Eigen::MatrixXd post_x = Eigen::MatrixXd::Zero(4, n), post_w = Eigen::MatrixXd::Zero(4, 3);
  post_x.block(0, ip, 4, np) = m.l * cp;
  post_x.block(0, ie, 4, 4) = Eigen::Matrix4d::Identity() - m.l * m.c;
  post_w.block(0, 1, 4, 2) = m.l;
  // u = u_r + k0 s^ + k1 (F^ - r) + k2 x_int + sum k_{3+j} z_j,  u_r = (r - r_prev) / (a T_s).
  Eigen::RowVectorXd ux = m.k[0] * post_x.row(0) + m.k[1] * post_x.row(1);
  Eigen::RowVectorXd uw = m.k[0] * post_w.row(0) + m.k[1] * post_w.row(1);
  ux(ii) += m.k[2];
  for (int j = 0; j < dc; ++j) ux(iz + j) += m.k[static_cast<std::size_t>(3 + j)];
  for (int j = 0; j < nv; ++j) ux(ivz + j) += m.k[static_cast<std::size_t>(3 + dc + j)];
  const double ur_r = 1.0 / (a * ts);
  ux(ir) -= ur_r;
  uw(0) += ur_r - m.k[1];
  // e_F = F^ - r
  Eigen::RowVectorXd ex = post_x.row(1), ew = post_w.row(1);
  ew(0) -= 1.0;
  Eigen::MatrixXd ax = Eigen::MatrixXd::Zero(n, n), bw = Eigen::MatrixXd::Zero(n, 3);
  const int last_h = ih + dp - 1;  // u_{k-dp}: what the plant sees in this sample
  ax.block(ip, ip, np, np) = plant.ad;
  ax.block(ip, last_h, np, 1) = plant.bd;
  ax.row(ih) = ux;  // h_1 <- u
  bw.row(ih) = uw;
  for (int j = 1; j < nh; ++j) ax(ih + j, ih + j - 1) = 1.0;
  // xhat-' = A x+ + B u_{k - D_c}: the controller's own history (u_[D] in the runtime).
  // The runtime shifts first, so u_{k-D} is h_{D} of the state before the shift when D <= dp;
  // the controller keeps its own command history, identical to the plant's h for j <= D.
  ax.block(ie, 0, 4, n) = m.a * post_x;
  bw.block(ie, 0, 4, 3) = m.a * post_w;
  ax.block(ie, ih + dc - 1, 4, 1) += m.b;
  if (nv > 0) {
    // The lag's states at k enter the prediction; both advance on the delayed commands.
    ax.block(ie, ivu, 4, 2) += m.a_v;
    ax.block(ivu, ivu, 2, 2) = rows.drive_a;
    ax.block(ivu, ih + dc - 1, 2, 1) = rows.drive_b;
    ax.block(ivz, ivz, 2, 2) = rows.drive_a;
    ax.block(ivz, iz + dc - 1, 2, 1) = rows.drive_b;
  }
  ax.row(ii) = -ts * ex;
  ax(ii, ii) += 1.0;
  bw.row(ii) = -ts * ew;
  {
    ax.row(iz) = ux;  // z_1 <- u - u_r
    bw.row(iz) = uw;
    ax(iz, ir) += ur_r;
    bw(iz, 0) -= ur_r;
    for (int j = 1; j < dc; ++j) ax(iz + j, iz + j - 1) = 1.0;
  }
  bw(ir, 0) = 1.0;  // r_prev <- r

  RigLoopPrediction out;
  out.spectral_radius = ax.eigenvalues().cwiseAbs().maxCoeff();
  if (!(out.spectral_radius < 1.0)) return out;
  // F_d -> F_s on a log grid to 250 Hz.
  const Eigen::MatrixXcd i_n = Eigen::MatrixXcd::Identity(n, n);
  bool crossed = false;
  for (double i = 0.0; i <= 400.0; i += 1.0) {
    const double f = 0.1 * std::pow(2500.0, i / 400.0);  // 0.1 .. 250 Hz
    const std::complex<double> z = std::polar(1.0, 2.0 * std::numbers::pi * f * ts);
    const Eigen::VectorXcd x = (z * i_n - ax.cast<std::complex<double>>())
                                   .partialPivLu()
                                   .solve(bw.col(0).cast<std::complex<double>>());
    const double g = std::abs(x(ip + 1));
    out.peak_gain = std::max(out.peak_gain, g);
    if (out.accurate_to_hz == 0.0 && std::abs(1.0 - x(ip + 1)) > 0.1) out.accurate_to_hz = f;
    if (!crossed && g < std::sqrt(0.5)) {
      out.bandwidth_hz = f;
      crossed = true;
    }
  }
  if (probe_hz > 0.0) {
    const std::complex<double> z = std::polar(1.0, 2.0 * std::numbers::pi * probe_hz * ts);
    out.probe_gain = (z * i_n - ax.cast<std::complex<double>>())
                         .partialPivLu()
                         .solve(bw.col(0).cast<std::complex<double>>())(ip + 1);
  }
  // Noise: Sigma = A Sigma A^T + B_n V B_n^T by doubling.
  const Eigen::MatrixXd bn = bw.rightCols(2);
  Eigen::MatrixXd sigma = bn * v * bn.transpose(), ak = ax;
  for (int it = 0; it < 60; ++it) {
    const Eigen::MatrixXd next = sigma + ak * sigma * ak.transpose();
    ak = ak * ak;
    const bool done = (next - sigma).norm() <= 1e-14 * next.norm();
    sigma = next;
    if (done) break;
  }
  const Eigen::RowVectorXd un = uw.rightCols(2);
  out.command_rms =
      std::sqrt((ux * sigma * ux.transpose())(0, 0) + (un * v * un.transpose())(0, 0));
  Eigen::RowVectorXd dux = ux;
  dux(ih) -= 1.0;  // u_k - u_{k-1}
  out.command_change_rms =
      std::sqrt((dux * sigma * dux.transpose())(0, 0) + (un * v * un.transpose())(0, 0));
  return out;
}

}  // namespace seactl
