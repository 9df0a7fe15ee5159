#include "seactl/control/sea_tuning_rules.h"

#include <cmath>

namespace seactl {
namespace {

// Tables 1-9 of Ghidini et al. as printed: 3 rows x 5 columns. Eqs. 17-18 write
//   K-hat = [1, f, f^2, h, h^2] M [1, J, J^2]^T
// with M 5 x 3, so the printed table is M^T: row i multiplies J_l-hat^i, column j multiplies
// the j-th of [1, f_m-hat, f_m-hat^2, h-hat, h-hat^2]. Read the other way (the 15 numbers filling
// M row by row) the rules miss their own target crossover by up to 147 % with Ms up to 2.3;
// read this way every table lands on w_dv within 2.7 % over the box (README, errata; checked by
// test/control/sea_tuning_rules_test.cpp).
//
// Table 4 prints four K_p,v rows. The first and the last are its J^0 and J^2 rows. The two in
// between are damaged copies of the J^1 row: the first is it with its minus signs lost, the
// second a further corrupted copy (-0.023902, 0.249430, -0.041724, 0.102130, -0.101528). Of the
// 4^5 candidate rows (per column: either printed entry, with either sign), those whose rule
// lands closest to its own target crossover w_dv = 6 over the box all carry -0.541794 and
// -0.787528 (max crossover error 0.6 %, next best family 1.6 %; the first printed row as it
// stands misses by 23 %, the second by 10 %). The remaining choices (0.240426 or 0.249430,
// 0.102126 or 0.102130, -0.025062 or -0.023902) move the crossover by < 0.1 %: the first copy's
// digits are kept, with its three lost signs restored.
constexpr TuningTables kTables = {
    // K_p,v-hat, Tables 1-8 (w_dv = 3..10)
    {// Table 1, w_dv = 3
     {{2.531878, -0.187629, 0.766849, 0.176141, 2.369994},
      {0.065366, 0.590771, -1.589730, 0.125980, -2.663157},
      {0.000677, -0.295008, 0.763627, -0.124333, 0.946668}},
     // Table 2, w_dv = 4
     {{3.708948, -0.108430, 0.377811, 0.037026, 1.437171},
      {0.011955, 0.260642, -0.653636, 0.130305, -1.496274},
      {0.003181, -0.116833, 0.292964, -0.071785, 0.498541}},
     // Table 3, w_dv = 5
     {{4.791588, -0.113563, 0.302272, 0.032533, 0.976789},
      {-0.003609, 0.189006, -0.436630, 0.068670, -0.936631},
      {0.003717, -0.074892, 0.180993, -0.036597, 0.298819}},
     // Table 4, w_dv = 6 (reconstructed, README errata)
     {{5.850311, -0.174389, 0.379250, 0.000514, 0.796468},
      {-0.025062, 0.240426, -0.541794, 0.102126, -0.787528},
      {0.010387, -0.094186, 0.217908, -0.049836, 0.261223}},
     // Table 5, w_dv = 7
     {{6.897957, -0.263959, 0.537100, -0.048779, 0.747911},
      {-0.054282, 0.386998, -0.835283, 0.186529, -0.833085},
      {0.020995, -0.150384, 0.344335, -0.088107, 0.301129}},
     // Table 6, w_dv = 8
     {{7.946372, -0.410546, 0.836845, -0.142072, 0.832658},
      {-0.101432, 0.656619, -1.444846, 0.373792, -1.122394},
      {0.040938, -0.269486, 0.621562, -0.175203, 0.448979}},
     // Table 7, w_dv = 9
     {{8.996517, -0.605634, 1.256875, -0.259264, 0.988444},
      {-0.163220, 1.035979, -2.316475, 0.619581, -1.544295},
      {0.068099, -0.440535, 1.022770, -0.291915, 0.659486}},
     // Table 8, w_dv = 10
     {{10.058496, -0.854067, 1.833301, -0.489032, 1.374578},
      {-0.257929, 1.543944, -3.549797, 1.106527, -2.438658},
      {0.111149, -0.676386, 1.604185, -0.522677, 1.091335}}},
    // K_i,v-hat, Tables 1-8
    {// Table 1, w_dv = 3
     {{0.001504, 3.001502, -0.006152, -0.000658, -0.009293},
      {0.051657, -0.256998, 0.367284, -0.000003, 0.009802},
      {0.010598, -0.028327, 0.025340, 0.000178, -0.003194}},
     // Table 2, w_dv = 4
     {{-0.003161, 4.029311, -0.046981, -0.000382, -0.009993},
      {0.127712, -0.628493, 0.890955, -0.000331, 0.009936},
      {0.015017, -0.008518, -0.026994, 0.000229, -0.003068}},
     // Table 3, w_dv = 5
     {{-0.009775, 5.061989, -0.088155, -0.000461, -0.010757},
      {0.249213, -1.201760, 1.679001, -0.000247, 0.010181},
      {0.014515, 0.064108, -0.166778, 0.000201, -0.003044}},
     // Table 4, w_dv = 6
     {{-0.015671, 6.076707, -0.089640, -0.000315, -0.012242},
      {0.418010, -1.954373, 2.674216, -0.000646, 0.011784},
      {0.007221, 0.196555, -0.397502, 0.000421, -0.003593}},
     // Table 5, w_dv = 7
     {{-0.017312, 7.046733, -0.007167, 0.000191, -0.014580},
      {0.631822, -2.839686, 3.784653, -0.001803, 0.015161},
      {-0.007112, 0.383480, -0.702280, 0.001026, -0.004937}},
     // Table 6, w_dv = 8
     {{-0.011250, 7.948294, 0.195722, 0.001579, -0.018751},
      {0.886549, -3.804287, 4.914911, -0.004912, 0.022654},
      {-0.027762, 0.613100, -1.055465, 0.002601, -0.008212}},
     // Table 7, w_dv = 9
     {{0.005449, 8.763461, 0.543840, 0.003918, -0.024746},
      {1.177551, -4.797556, 5.980280, -0.010142, 0.034360},
      {-0.053453, 0.871060, -1.428947, 0.005280, -0.013569}},
     // Table 8, w_dv = 10
     {{0.034812, 9.481141, 1.048431, 0.009575, -0.037039},
      {1.500984, -5.778026, 6.918657, -0.022352, 0.059535},
      {-0.082965, 1.143977, -1.799310, 0.011330, -0.025308}}},
    // K_p,p-hat, Table 9
    {{0.063902, 0.152822, -0.281618, -0.057527, 2.330662},
     {0.035825, -0.212446, 0.385927, 0.071206, -2.876210},
     {-0.019325, 0.069888, -0.132506, 0.059622, 0.735524}},
    // K_d,p-hat, Table 9
    {{0.026688, -0.275392, 0.682902, -0.568180, 2.708334},
     {-0.042239, 0.780534, -1.706131, 0.081026, -1.507766},
     {0.026225, -0.414427, 0.850398, 0.176679, 0.063388}},
};

double reduced_or_nan(double v) { return std::isfinite(v) ? v : std::nan(""); }

}  // namespace

const TuningTables& tuning_tables() noexcept { return kTables; }

std::string_view to_string(TuningStatus s) {
  switch (s) {
    case TuningStatus::kOk:
      return "ok";
    case TuningStatus::kBadVelocityCrossover:
      return "w_dv is not one of Tables 1-8's 3, 4, ..., 10";
    case TuningStatus::kNonFinite:
      return "a joint parameter is not finite (or J_m, k, J_l not positive)";
    case TuningStatus::kLinkInertiaOutOfBox:
      return "J_l-hat = J_l / J_m outside the tuning rules' box [0.5, 2]";
    case TuningStatus::kMotorFrictionOutOfBox:
      return "f_m-hat outside the tuning rules' box [0, 0.5]";
    case TuningStatus::kSpringDampingOutOfBox:
      return "h-hat outside the tuning rules' box [0, 0.5]";
  }
  return "unknown";
}

ReducedJoint reduce_joint(const RotaryJointLinearModel& m) noexcept {
  ReducedJoint r;
  r.natural_frequency = std::sqrt(m.k / m.jm);  // Eq. 6: s = sqrt(k / J_m) s-hat
  r.link_inertia = m.jl / m.jm;
  r.motor_friction = reduced_or_nan(m.fm / m.k * r.natural_frequency);
  r.spring_damping = reduced_or_nan(m.h / m.k * r.natural_frequency);
  return r;
}

double evaluate_tuning_rule(const double (&t)[3][5], const ReducedJoint& j) noexcept {
  const double f = j.motor_friction, h = j.spring_damping, J = j.link_inertia;
  const double u[5] = {1.0, f, f * f, h, h * h};
  const double v[3] = {1.0, J, J * J};
  double sum = 0.0;
  for (int i = 0; i < 3; ++i) {
    double row = 0.0;
    for (int c = 0; c < 5; ++c) row += t[i][c] * u[c];
    sum += v[i] * row;
  }
  return sum;
}

TuningStatus validate_tuning_input(const RotaryJointLinearModel& m,
                                   int velocity_crossover) noexcept {
  using B = TuningRuleBox;
  if (velocity_crossover < B::kVelocityCrossoverMin ||
      velocity_crossover > B::kVelocityCrossoverMax) {
    return TuningStatus::kBadVelocityCrossover;
  }
  const bool finite = std::isfinite(m.jm) && std::isfinite(m.jl) && std::isfinite(m.fm) &&
                      std::isfinite(m.k) && std::isfinite(m.h);
  if (!finite || !(m.jm > 0.0) || !(m.k > 0.0) || !(m.jl > 0.0)) return TuningStatus::kNonFinite;
  const ReducedJoint r = reduce_joint(m);
  if (!(r.link_inertia >= B::kLinkInertiaMin && r.link_inertia <= B::kLinkInertiaMax)) {
    return TuningStatus::kLinkInertiaOutOfBox;
  }
  if (!(r.motor_friction >= B::kMotorFrictionMin && r.motor_friction <= B::kMotorFrictionMax)) {
    return TuningStatus::kMotorFrictionOutOfBox;
  }
  if (!(r.spring_damping >= B::kSpringDampingMin && r.spring_damping <= B::kSpringDampingMax)) {
    return TuningStatus::kSpringDampingOutOfBox;
  }
  return TuningStatus::kOk;
}

TuningStatus tune_cascade(const RotaryJointLinearModel& m, int velocity_crossover,
                          CascadeGains& out) noexcept {
  const TuningStatus s = validate_tuning_input(m, velocity_crossover);
  if (s != TuningStatus::kOk) return s;
  const ReducedJoint r = reduce_joint(m);
  const auto i =
      static_cast<std::size_t>(velocity_crossover - TuningRuleBox::kVelocityCrossoverMin);
  ReducedCascadeGains g;
  g.kp_v = evaluate_tuning_rule(kTables.kp_v[i], r);  // Eq. 17
  g.ki_v = evaluate_tuning_rule(kTables.ki_v[i], r);
  g.kp_p = evaluate_tuning_rule(kTables.kp_p, r);  // Eq. 18, Table 9
  g.kd_p = evaluate_tuning_rule(kTables.kd_p, r);
  g.tf_p = TuningRuleBox::kReducedFilterTime;
  const double wn = r.natural_frequency;
  out.reduced = g;
  out.joint = r;
  out.velocity_crossover = velocity_crossover;
  out.kp_v = g.kp_v * m.k / wn;  // Eq. 10
  out.ki_v = g.ki_v * m.k;
  // Eq. 14 (its right-hand column prints K-hat_p,v and T_f,v for K-hat_p,p and T_f,p).
  out.kp_p = g.kp_p * wn;
  out.kd_p = g.kd_p;
  out.tf_p = g.tf_p / wn;
  return TuningStatus::kOk;
}

}  // namespace seactl
