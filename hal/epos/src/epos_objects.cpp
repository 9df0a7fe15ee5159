#include "seactl/hal/epos/epos_objects.h"

namespace seactl::hal::epos {

std::vector<canopen::PdoConfig> velocity_axis_pdos(const config::EposOptions& o) {
  const auto node = static_cast<canid_t>(o.node_id);
  const bool epos4 = o.device == config::EposDevice::kEpos4;
  canopen::PdoConfig rpdo1{false,
                           1,
                           canopen::kRpdoBase[0] + node,
                           1,
                           {{od::kControlword, 0, 16}, {od::kTargetVelocity, 0, 32}}};
  canopen::PdoConfig tpdo1{true,
                           1,
                           canopen::kTpdoBase[0] + node,
                           1,
                           {{od::kStatusword, 0, 16},
                            {od::kPositionActual, 0, 32},
                            {epos4 ? od::kAnalogInputEpos4 : od::kAnalogInputEpos2, 1, 16}}};
  canopen::PdoConfig tpdo2{true,
                           2,
                           canopen::kTpdoBase[1] + node,
                           1,
                           {{od::kVelocityActual, 0, 32},
                            epos4 ? canopen::PdoEntry{od::kCurrentActualEpos4, 2, 32}
                                  : canopen::PdoEntry{od::kCurrentActualEpos2, 0, 16}}};
  std::vector<canopen::PdoConfig> pdos{rpdo1, tpdo1, tpdo2};
  add_emergency_stop_pdo(o, pdos);
  return pdos;
}

canopen::PdoEntry digital_inputs_entry(config::EposDevice device) {
  return device == config::EposDevice::kEpos4
             ? canopen::PdoEntry{od::kDigitalInputs, 0, 32}
             : canopen::PdoEntry{od::kDigitalInputFunctionalitiesEpos2, 1, 16};
}

void add_emergency_stop_pdo(const config::EposOptions& o, std::vector<canopen::PdoConfig>& pdos) {
  if (!o.emergency_stop_bit) return;
  pdos.push_back({true,
                  3,
                  canopen::kTpdoBase[2] + static_cast<canid_t>(o.node_id),
                  1,
                  {digital_inputs_entry(o.device)}});
}

}  // namespace seactl::hal::epos
