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
  return {rpdo1, tpdo1, tpdo2};
}

}  // namespace seactl::hal::epos
