#include "seactl/model/srpar_transfer_function.h"

namespace seactl {

SrparLumpedModel srpar_lumped_model(const SrparPlatform& p, const AnkleImpedance& ankle) {
  SrparLumpedModel m{};
  const double j2 = p.jacobian * p.jacobian;
  m.m_meq = p.m_meq();
  m.b_meq = p.b_meq();
  m.m_l = (p.platform_inertia + ankle.inertia) / j2;
  m.b_l = (p.platform_damping + ankle.damping) / j2;
  m.k_l = ankle.stiffness / j2;
  m.ks = p.spring_stiffness;
  m.a = p.motor_to_nut();
  m.kt = p.torque_constant;
  m.kp = p.drive.kp;
  m.ki = p.drive.ki;
  m.jac = p.jacobian;
  return m;
}

namespace {

// s Z_l = M_l s^2 + B_l s + K_l,  s K_PI = K_p s + K_i,
// s Z_m' = M_meq s^2 + (B_meq + a^2 K_t K_p) s + a^2 K_t K_i.
struct Impedances {
  Polynomial szl, szm, skpi;
  Polynomial char_poly;  // s [s Z_m' Z_l + K_s (Z_l + Z_m')]
};

Impedances impedances(const SrparLumpedModel& m) {
  Impedances z;
  z.szl = {m.m_l, m.b_l, m.k_l};
  z.skpi = {m.kp, m.ki};
  const double a2kt = m.a * m.a * m.kt;
  z.szm = {m.m_meq, m.b_meq + a2kt * m.kp, a2kt * m.ki};
  // s Z_m' Z_l = (sZ_m')(sZ_l)/s and K_s (Z_l + Z_m') = K_s (sZ_l + sZ_m')/s, so the
  // denominator of both transfer functions is [(sZ_m')(sZ_l) + K_s (sZ_l + sZ_m')] / s.
  z.char_poly = poly_add(poly_multiply(z.szm, z.szl), poly_scale(poly_add(z.szl, z.szm), m.ks));
  return z;
}

}  // namespace

TransferFunction srpar_force_per_velocity_command(const SrparLumpedModel& m) {
  const Impedances z = impedances(m);
  // Numerator K_s a K_t K_PI Z_l = K_s a K_t (sK_PI)(sZ_l) / s^2; denominator = char_poly / s.
  // Ratio: K_s a K_t (sK_PI)(sZ_l) / (s * char_poly).
  TransferFunction tf;
  tf.num = poly_scale(poly_multiply(z.skpi, z.szl), m.ks * m.a * m.kt);
  tf.den = poly_multiply(z.char_poly, Polynomial{1.0, 0.0});
  return tf;
}

TransferFunction srpar_force_per_patient_torque(const SrparLumpedModel& m) {
  const Impedances z = impedances(m);
  // Numerator K_s J^-1 Z_m' = K_s J^-1 (sZ_m') / s; denominator = char_poly / s.
  TransferFunction tf;
  tf.num = poly_scale(z.szm, m.ks / m.jac);
  tf.den = z.char_poly;
  return tf;
}

}  // namespace seactl
