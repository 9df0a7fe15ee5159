#include "seactl/estimation/patient_torque_observer.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace seactl {

const char* PatientTorqueObserver::check(const PatientTorqueObserverParams& p) {
  if (!(p.sample_time > 0.0) || !std::isfinite(p.sample_time)) return "sample_time > 0";
  if (!(p.jacobian > 0.0) || !std::isfinite(p.jacobian)) return "jacobian > 0";
  if (!(p.platform_inertia >= 0.0) || !(p.platform_damping >= 0.0)) {
    return "platform inertia and damping >= 0";
  }
  if (!StateVariableFilter::valid(p.bandwidth, p.sample_time)) {
    return "bandwidth > 0 with 2 pi f T_s <= 0.2";
  }
  return nullptr;
}

PatientTorqueObserver::PatientTorqueObserver(const PatientTorqueObserverParams& p) : p_(p) {
  if (const char* why = check(p)) {
    throw std::invalid_argument(std::string("PatientTorqueObserver: expected ") + why);
  }
  phi_ = StateVariableFilter(p.bandwidth, p.sample_time);
  force_ = StateVariableFilter(p.bandwidth, p.sample_time);
}

void PatientTorqueObserver::reset() {
  started_ = false;
  tau_ = 0.0;
}

double PatientTorqueObserver::update(double spring_force, double ankle_angle,
                                     const ObserverAnkleModel& m) noexcept {
  if (!started_) {
    phi_.reset(ankle_angle);
    force_.reset(spring_force);
    started_ = true;
  }
  phi_.update(ankle_angle);
  force_.update(spring_force);
  const double jl = p_.platform_inertia + m.inertia;
  const double cl = p_.platform_damping + m.damping;
  tau_ = p_.jacobian * force_.y() - jl * phi_.ddy() - cl * phi_.dy() - m.stiffness * phi_.y();
  return tau_;
}

}  // namespace seactl
