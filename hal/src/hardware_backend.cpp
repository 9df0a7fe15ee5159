#include "seactl/hal/hardware_backend.h"

namespace seactl::hal {
namespace {

template <typename F>
HalStatus for_each(std::span<HardwareComponent* const> cs, F f) {
  for (HardwareComponent* c : cs) {
    const HalStatus s = f(*c);
    if (s != HalStatus::kOk) return s;
  }
  return HalStatus::kOk;
}

}  // namespace

HalStatus HardwareBackend::configure_all() {
  return for_each(components(), [](HardwareComponent& c) { return c.configure(); });
}
HalStatus HardwareBackend::activate_all() {
  return for_each(components(), [](HardwareComponent& c) { return c.activate(); });
}
HalStatus HardwareBackend::deactivate_all() {
  return for_each(components(), [](HardwareComponent& c) { return c.deactivate(); });
}

}  // namespace seactl::hal
