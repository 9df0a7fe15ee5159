#include "seactl/control/sea_loop_analysis.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace seactl {
namespace {

using C = std::complex<double>;

/// The rig's measured motor velocity per torque, sampled: ZOH torque -> theta (Eq. 2 / s),
/// sampled, then backward difference and the estimator's filter.
C sampled_velocity_plant(const RotaryJointLinearModel& m, double w, const LoopSampling& s) {
  const TransferFunction v = rotary_motor_velocity_per_torque(m);
  TransferFunction theta{v.num, poly_multiply(v.den, {1.0, 0.0})};
  const double ts = s.sample_time;
  const C z = std::exp(C(0.0, w * ts));
  const C diff = (1.0 - 1.0 / z) / ts;
  C filter = 1.0;
  if (s.velocity_cutoff > 0.0) {
    const double a = 1.0 - std::exp(-2.0 * std::numbers::pi * s.velocity_cutoff * ts);
    filter = a / (1.0 - (1.0 - a) / z);
  }
  return theta.zoh_response_by_residues(w, ts) * diff * filter;
}

}  // namespace

C velocity_loop(const RotaryJointLinearModel& m, const CascadeGains& g, double w,
                const LoopSampling& s) {
  if (!s.sampled) {
    const C jw(0.0, w);
    return (g.kp_v + g.ki_v / jw) * rotary_motor_velocity_per_torque(m).eval(jw);
  }
  const double ts = s.sample_time;
  const C z = std::exp(C(0.0, w * ts));
  const C pi = g.kp_v + g.ki_v * ts / (z - 1.0);  // forward-Euler integrator
  return pi * sampled_velocity_plant(m, w, s) * std::pow(z, -s.delay_samples);
}

C position_loop(const RotaryJointLinearModel& m, const CascadeGains& g, double w,
                const LoopSampling& s) {
  const C jw(0.0, w);
  // q / theta-dot of Eq. 1's link equation: (h s + k) / (s (J_l s^2 + h s + k)).
  const C link = (m.h * jw + m.k) / (jw * (m.jl * jw * jw + m.h * jw + m.k));
  if (!s.sampled) {
    const C lv = velocity_loop(m, g, w, s);
    const C pd = g.kp_p + g.kd_p * jw / (g.tf_p * jw + 1.0);
    return pd * lv / (1.0 + lv) * link;
  }
  // Sampled: the inner loop closed on its sampled measurement; what the link does per motor
  // velocity taken at the sampled response of the true velocity (the inner loop's bandwidth is
  // far below Nyquist, so the link path is evaluated continuously, the controllers sampled).
  const double ts = s.sample_time;
  const C z = std::exp(C(0.0, w * ts));
  const C pi = g.kp_v + g.ki_v * ts / (z - 1.0);
  const C delay = std::pow(z, -s.delay_samples);
  const TransferFunction v = rotary_motor_velocity_per_torque(m);
  const C true_velocity = v.zoh_response_by_residues(w, ts);  // torque -> sampled d theta
  const C measured = sampled_velocity_plant(m, w, s);
  // d theta / d theta_sp with the PI acting on the measured velocity.
  const C inner = pi * delay * true_velocity / (1.0 + pi * delay * measured);
  const C pd = g.kp_p + g.kd_p * (1.0 - 1.0 / z) / ((1.0 - 1.0 / z) * g.tf_p + ts);
  return pd * inner * link;
}

C position_tracking(const RotaryJointLinearModel& m, const CascadeGains& g, double w,
                    const LoopSampling& s) {
  const C jw(0.0, w);
  if (!s.sampled) {
    const C pd = g.kp_p + g.kd_p * jw / (g.tf_p * jw + 1.0);
    const C pi = g.kp_v + g.ki_v / jw;
    const C gq = rotary_link_position_per_torque(m).eval(jw);
    const C gv = rotary_motor_velocity_per_torque(m).eval(jw);
    return gq * pi * (pd + jw) / (1.0 + pi * (pd * gq + gv));
  }
  const double ts = s.sample_time;
  const C z = std::exp(C(0.0, w * ts));
  const C pi = g.kp_v + g.ki_v * ts / (z - 1.0);  // forward-Euler integrator
  const C pd = g.kp_p + g.kd_p * (1.0 - 1.0 / z) / ((1.0 - 1.0 / z) * g.tf_p + ts);  // backward
  const C delayed_pi = pi * std::pow(z, -s.delay_samples);
  const C gq = rotary_link_position_per_torque(m).zoh_response_by_residues(w, ts);
  const C gv = sampled_velocity_plant(m, w, s);
  return gq * delayed_pi * (pd + jw) / (1.0 + delayed_pi * (pd * gq + gv));
}

LoopMargins sweep_loop(const std::function<C(double)>& loop, double w_lo, double w_hi, int points) {
  LoopMargins r;
  r.phase_margin_deg = 180.0;
  const double step = std::log(w_hi / w_lo) / (points - 1);
  double prev_w = 0.0, prev_m = 0.0;
  C prev_l;
  for (int i = 0; i < points; ++i) {
    const double w = w_lo * std::exp(step * i);
    const C l = loop(w);
    const double mag = std::abs(l);
    const double sens = 1.0 / std::abs(1.0 + l);
    if (sens > r.max_sensitivity) {
      r.max_sensitivity = sens;
      r.ms_frequency = w;
    }
    if (i > 0 && (prev_m - 1.0) * (mag - 1.0) < 0.0) {
      const double a = std::log(prev_m), b = std::log(mag);
      const double t = a / (a - b);
      const double wc = std::exp(std::log(prev_w) + t * (std::log(w) - std::log(prev_w)));
      r.crossovers.push_back(wc);
      const C lc = prev_l + t * (l - prev_l);
      // Phase margin: the phase's distance to -180 deg, 180 - |arg L| with arg in (-180, 180]
      // (an antiresonance can lift the phase above 0; the distance is what matters there).
      const double phase = std::arg(lc) * 180.0 / std::numbers::pi;
      r.phase_margin_deg = std::min(r.phase_margin_deg, 180.0 - std::abs(phase));
    }
    prev_w = w;
    prev_m = mag;
    prev_l = l;
  }
  return r;
}

CascadeRobustness analyse_cascade(const RotaryJointLinearModel& m, int velocity_crossover,
                                  const LoopSampling& sampling) {
  CascadeRobustness r;
  r.status = tune_cascade(m, velocity_crossover, r.gains);
  if (r.status != TuningStatus::kOk) return r;
  const double wn = r.gains.joint.natural_frequency;
  const CascadeGains& g = r.gains;
  const LoopSampling continuous{};
  r.inner = sweep_loop([&](double w) { return velocity_loop(m, g, w, continuous); }, 1e-3 * wn,
                       1e3 * wn, 12000);
  r.outer = sweep_loop([&](double w) { return position_loop(m, g, w, continuous); }, 1e-3 * wn,
                       1e3 * wn, 12000);
  if (sampling.sampled) {
    // Up to just below the Nyquist frequency pi / T_s.
    const double nyquist = std::numbers::pi / sampling.sample_time;
    r.inner_sampled = sweep_loop([&](double w) { return velocity_loop(m, g, w, sampling); },
                                 1e-3 * wn, 0.999 * nyquist, 12000);
    r.outer_sampled = sweep_loop([&](double w) { return position_loop(m, g, w, sampling); },
                                 1e-3 * wn, 0.999 * nyquist, 12000);
  }
  return r;
}

std::vector<BoxPoint> sweep_tuning_box(int velocity_crossover, int n) {
  std::vector<BoxPoint> out;
  const auto at = [n](double lo, double hi, int i) {
    return n > 1 ? lo + (hi - lo) * i / (n - 1) : lo;
  };
  using B = TuningRuleBox;
  for (int a = 0; a < n; ++a) {
    for (int b = 0; b < n; ++b) {
      for (int c = 0; c < n; ++c) {
        BoxPoint p;
        p.link_inertia = at(B::kLinkInertiaMin, B::kLinkInertiaMax, a);
        p.motor_friction = at(B::kMotorFrictionMin, B::kMotorFrictionMax, b);
        p.spring_damping = at(B::kSpringDampingMin, B::kSpringDampingMax, c);
        const RotaryJointLinearModel m{1.0, p.link_inertia, p.motor_friction, 1.0,
                                       p.spring_damping};
        const CascadeRobustness r = analyse_cascade(m, velocity_crossover, LoopSampling{});
        if (r.status != TuningStatus::kOk) continue;
        p.inner_ms = r.inner.max_sensitivity;
        p.outer_ms = r.outer.max_sensitivity;
        p.inner_crossover = r.inner.highest_crossover();
        p.outer_crossover = r.outer.highest_crossover();
        out.push_back(p);
      }
    }
  }
  return out;
}

}  // namespace seactl
