#include "seactl/experiments/nyquist_curves.h"

#include <algorithm>
#include <cmath>

#include "seactl/control/sea_tuning_rules.h"

namespace seactl::experiments {
namespace {

void add(NyquistReport& r, const RotaryJointLinearModel& m, bool tested, std::size_t points) {
  const CascadeRobustness a = analyse_cascade(m, r.velocity_crossover, LoopSampling{});
  if (a.status != TuningStatus::kOk) return;
  NyquistCurve in, out;
  for (NyquistCurve* c : {&in, &out}) {
    c->link_inertia = m.jl;
    c->motor_friction = m.fm;
    c->spring_damping = m.h;
    c->tested_joint = tested;
    c->frequency.reserve(points);
    c->loop.reserve(points);
  }
  in.ms = a.inner.max_sensitivity;
  out.ms = a.outer.max_sensitivity;
  const double r_step = std::log(1e5) / static_cast<double>(points - 1);
  for (std::size_t i = 0; i < points; ++i) {
    const double w = 1e-2 * std::exp(r_step * static_cast<double>(i));
    in.frequency.push_back(w);
    out.frequency.push_back(w);
    in.loop.push_back(velocity_loop(m, a.gains, w));
    out.loop.push_back(position_loop(m, a.gains, w));
  }
  r.max_inner_ms = std::max(r.max_inner_ms, in.ms);
  r.max_outer_ms = std::max(r.max_outer_ms, out.ms);
  r.inner.push_back(std::move(in));
  r.outer.push_back(std::move(out));
}

}  // namespace

NyquistReport nyquist_curves(int velocity_crossover, int box_points,
                             const std::optional<RotaryJointLinearModel>& tested,
                             std::size_t points) {
  NyquistReport r;
  r.velocity_crossover = velocity_crossover;
  points = std::max<std::size_t>(points, 2);
  using B = TuningRuleBox;
  const auto at = [box_points](double lo, double hi, int i) {
    return box_points > 1 ? lo + (hi - lo) * i / (box_points - 1) : lo;
  };
  for (int a = 0; a < box_points; ++a) {
    for (int b = 0; b < box_points; ++b) {
      for (int c = 0; c < box_points; ++c) {
        const RotaryJointLinearModel m{1.0, at(B::kLinkInertiaMin, B::kLinkInertiaMax, a),
                                       at(B::kMotorFrictionMin, B::kMotorFrictionMax, b), 1.0,
                                       at(B::kSpringDampingMin, B::kSpringDampingMax, c)};
        add(r, m, false, points);
      }
    }
  }
  if (tested) {
    const ReducedJoint j = reduce_joint(*tested);
    add(r, RotaryJointLinearModel{1.0, j.link_inertia, j.motor_friction, 1.0, j.spring_damping},
        true, points);
  }
  return r;
}

}  // namespace seactl::experiments
