#pragma once

// The built-in device descriptions of the drives the EPOS backend supports: the entries of the
// vendor's own device description (EDS/DCF) for every object the master reads or writes and
// the virtual drive serves, with the type, access, PDO mapping and value range the vendor's file
// gives. Used when a run file names no `epos.device_description`; a lab's own DCF (exported
// from EPOS Studio for its drive) replaces it. test/epos/device_description_test.cpp checks
// each entry against maxon's files where they are at hand (tools/device_descriptions.sh).

#include <memory>

#include "seactl/config/epos_options.h"
#include "seactl/hal/canopen/device_description.h"

namespace seactl::hal::epos {

/// EPOS4: maxon's DCF of the EPOS4 Module 50/15, firmware (software version) 0x0170, hardware
/// 0x6552, written by "EPOS4 Device Driver 3.7.1.0" on 2021-09-14 (maxon's maxon_epos4_ros1
/// package, epos4_50_15_can_ec90flat_gp52c_mile800_node1.dcf).
/// EPOS2: maxon's EDS of the EPOS2 70/10, firmware 0x2122, hardware 0x6420 (2011-03-02).
/// Velocity-unit ranges are the files' literal ones (their 0x60A9 is rpm; the EPOS2 has no
/// 0x60A9 and works in rpm): see epos_startup.h for how the master keeps every value inside.
const canopen::DeviceDescription& builtin_description(config::EposDevice device);

/// The description a run file's `epos:` section names: its device_description file (parsed for
/// node_id; std::runtime_error naming the file and line), else the built-in table of `device`.
std::shared_ptr<const canopen::DeviceDescription> drive_description(const config::EposOptions& o);

}  // namespace seactl::hal::epos
