// The built-in EPOS4 and EPOS2 object tables (epos_device_tables.h): the entries of maxon's
// device descriptions that seactl uses, as the files give them (type, access, PDO mapping,
// LowLimit/HighLimit). Transcribed, not generated at build time: the files are maxon's and are
// not part of this repository.
#include "seactl/hal/epos/epos_device_tables.h"

#include <cstdint>
#include <optional>

namespace seactl::hal::epos {

namespace {

using T = canopen::DataType;
using A = canopen::Access;

struct Row {
  std::uint16_t index;
  std::uint8_t sub;
  T type;
  A access;
  bool mappable;
  std::optional<std::int64_t> low, high;
  const char* name;
};

/// PDO mapping parameters 0x1600-0x1603 / 0x1A00-0x1A03: sub-index 1..`entries` UNSIGNED32 rw
/// (the count at sub-index 0 is a row of its own: its range differs between the drives).
void add_mapping_entries(canopen::DeviceDescription& d, int entries) {
  for (std::uint16_t base : {std::uint16_t{0x1600}, std::uint16_t{0x1A00}}) {
    for (std::uint16_t p = 0; p < 4; ++p) {
      for (int s = 1; s <= entries; ++s) {
        canopen::ObjectDescription o;
        o.index = static_cast<std::uint16_t>(base + p);
        o.sub = static_cast<std::uint8_t>(s);
        o.type = T::kUnsigned32;
        o.access = A::kRw;
        o.name = "mapped object " + std::to_string(s);
        d.add(o);
      }
    }
  }
}

canopen::DeviceDescription build(const char* source, const char* product,
                                 std::uint32_t product_number, std::uint32_t revision,
                                 const char* software, std::initializer_list<Row> rows,
                                 int mapping_entries) {
  canopen::DeviceDescription d;
  d.source = source;
  d.product = product;
  d.vendor_number = 0x000000FB;
  d.product_number = product_number;
  d.revision_number = revision;
  d.software_version = software;
  for (const Row& r : rows) {
    canopen::ObjectDescription o;
    o.index = r.index;
    o.sub = r.sub;
    o.type = r.type;
    o.access = r.access;
    o.pdo_mappable = r.mappable;
    o.low = r.low;
    o.high = r.high;
    o.name = r.name;
    d.add(o);
  }
  add_mapping_entries(d, mapping_entries);
  return d;
}

}  // namespace

const canopen::DeviceDescription& builtin_description(config::EposDevice device) {
  static const canopen::DeviceDescription epos4 = build(
      "built-in: maxon DCF of the EPOS4 Module 50/15, firmware 0x0170", "EPOS4 Module 50/15",
      0x65520000, 0x01700000, "0x0170",
      {
          {0x1000, 0x00, T::kUnsigned32, A::kRo, false, {}, {}, "Device type"},
          {0x1001, 0x00, T::kUnsigned8, A::kRo, false, {}, {}, "Error register"},
          {0x1003, 0x00, T::kUnsigned8, A::kRw, false, {}, {}, "Number of errors"},
          {0x1003, 0x01, T::kUnsigned32, A::kRo, false, {}, {}, "Error history 1"},
          {0x1003, 0x02, T::kUnsigned32, A::kRo, false, {}, {}, "Error history 2"},
          {0x1003, 0x03, T::kUnsigned32, A::kRo, false, {}, {}, "Error history 3"},
          {0x1003, 0x04, T::kUnsigned32, A::kRo, false, {}, {}, "Error history 4"},
          {0x1003, 0x05, T::kUnsigned32, A::kRo, false, {}, {}, "Error history 5"},
          {0x1008, 0x00, T::kVisibleString, A::kRo, false, {}, {}, "Manufacturer device name"},
          {0x1016, 0x00, T::kUnsigned8, A::kRo, false, {}, {}, "Highest sub-index supported"},
          {0x1016, 0x01, T::kUnsigned32, A::kRw, false, {}, {}, "Consumer 1 heartbeat time"},
          {0x1016, 0x02, T::kUnsigned32, A::kRw, false, {}, {}, "Consumer 2 heartbeat time"},
          {0x1017, 0x00, T::kUnsigned16, A::kRw, false, {}, {}, "Producer heartbeat time"},
          {0x1018, 0x00, T::kUnsigned8, A::kRo, false, {}, {}, "Highest sub-index supported"},
          {0x1018, 0x01, T::kUnsigned32, A::kRo, false, {}, {}, "Vendor ID"},
          {0x1018, 0x02, T::kUnsigned32, A::kRo, false, {}, {}, "Product code"},
          {0x1018, 0x03, T::kUnsigned32, A::kRo, false, {}, {}, "Revision number"},
          {0x1018, 0x04, T::kUnsigned32, A::kRo, false, {}, {}, "Serial number"},
          {0x1400, 0x00, T::kUnsigned8, A::kRo, false, {}, {}, "Highest sub-index supported"},
          {0x1400, 0x01, T::kUnsigned32, A::kRw, false, {}, {}, "COB-ID used by RxPDO 1"},
          {0x1400, 0x02, T::kUnsigned8, A::kRw, false, {}, {}, "Transmission type RxPDO 1"},
          {0x1401, 0x00, T::kUnsigned8, A::kRo, false, {}, {}, "Highest sub-index supported"},
          {0x1401, 0x01, T::kUnsigned32, A::kRw, false, {}, {}, "COB-ID used by RxPDO 2"},
          {0x1401, 0x02, T::kUnsigned8, A::kRw, false, {}, {}, "Transmission type RxPDO 2"},
          {0x1402, 0x00, T::kUnsigned8, A::kRo, false, {}, {}, "Highest sub-index supported"},
          {0x1402, 0x01, T::kUnsigned32, A::kRw, false, {}, {}, "COB-ID used by RxPDO 3"},
          {0x1402, 0x02, T::kUnsigned8, A::kRw, false, {}, {}, "Transmission type RxPDO 3"},
          {0x1403, 0x00, T::kUnsigned8, A::kRo, false, {}, {}, "Highest sub-index supported"},
          {0x1403, 0x01, T::kUnsigned32, A::kRw, false, {}, {}, "COB-ID used by RxPDO 4"},
          {0x1403, 0x02, T::kUnsigned8, A::kRw, false, {}, {}, "Transmission type RxPDO 4"},
          {0x1600, 0x00, T::kUnsigned8, A::kRw, false, 0, 12,
           "Number of mapped objects in RxPDO 1"},
          {0x1601, 0x00, T::kUnsigned8, A::kRw, false, 0, 12,
           "Number of mapped objects in RxPDO 2"},
          {0x1602, 0x00, T::kUnsigned8, A::kRw, false, 0, 12,
           "Number of mapped objects in RxPDO 3"},
          {0x1603, 0x00, T::kUnsigned8, A::kRw, false, 0, 12,
           "Number of mapped objects in RxPDO 4"},
          {0x1A00, 0x00, T::kUnsigned8, A::kRw, false, 0, 12,
           "Number of mapped objects in TxPDO 1"},
          {0x1A01, 0x00, T::kUnsigned8, A::kRw, false, 0, 12,
           "Number of mapped objects in TxPDO 2"},
          {0x1A02, 0x00, T::kUnsigned8, A::kRw, false, 0, 12,
           "Number of mapped objects in TxPDO 3"},
          {0x1A03, 0x00, T::kUnsigned8, A::kRw, false, 0, 12,
           "Number of mapped objects in TxPDO 4"},
          {0x1800, 0x00, T::kUnsigned8, A::kRo, false, {}, {}, "Highest sub-index supported"},
          {0x1800, 0x01, T::kUnsigned32, A::kRw, false, {}, {}, "COB-ID used by TxPDO 1"},
          {0x1800, 0x02, T::kUnsigned8, A::kRw, false, {}, {}, "Transmission type TxPDO 1"},
          {0x1800, 0x03, T::kUnsigned16, A::kRw, false, {}, {}, "Inhibit time TxPDO 1"},
          {0x1801, 0x00, T::kUnsigned8, A::kRo, false, {}, {}, "Highest sub-index supported"},
          {0x1801, 0x01, T::kUnsigned32, A::kRw, false, {}, {}, "COB-ID used by TxPDO 2"},
          {0x1801, 0x02, T::kUnsigned8, A::kRw, false, {}, {}, "Transmission type TxPDO 2"},
          {0x1801, 0x03, T::kUnsigned16, A::kRw, false, {}, {}, "Inhibit time TxPDO 2"},
          {0x1802, 0x00, T::kUnsigned8, A::kRo, false, {}, {}, "Highest sub-index supported"},
          {0x1802, 0x01, T::kUnsigned32, A::kRw, false, {}, {}, "COB-ID used by TxPDO 3"},
          {0x1802, 0x02, T::kUnsigned8, A::kRw, false, {}, {}, "Transmission type TxPDO 3"},
          {0x1802, 0x03, T::kUnsigned16, A::kRw, false, {}, {}, "Inhibit time TxPDO 3"},
          {0x1803, 0x00, T::kUnsigned8, A::kRo, false, {}, {}, "Highest sub-index supported"},
          {0x1803, 0x01, T::kUnsigned32, A::kRw, false, {}, {}, "COB-ID used by TxPDO 4"},
          {0x1803, 0x02, T::kUnsigned8, A::kRw, false, {}, {}, "Transmission type TxPDO 4"},
          {0x1803, 0x03, T::kUnsigned16, A::kRw, false, {}, {}, "Inhibit time TxPDO 4"},
          {0x603F, 0x00, T::kUnsigned16, A::kRo, true, {}, {}, "Error code"},
          {0x6040, 0x00, T::kUnsigned16, A::kRw, true, {}, {}, "Controlword"},
          {0x6041, 0x00, T::kUnsigned16, A::kRo, true, {}, {}, "Statusword"},
          {0x6007, 0x00, T::kInteger16, A::kRw, false, {}, {}, "Abort connection option code"},
          {0x605A, 0x00, T::kInteger16, A::kRw, false, {}, {}, "Quick stop option code"},
          {0x6060, 0x00, T::kInteger8, A::kRw, true, {}, {}, "Modes of operation"},
          {0x6061, 0x00, T::kInteger8, A::kRo, true, {}, {}, "Modes of operation display"},
          {0x6064, 0x00, T::kInteger32, A::kRo, true, {}, {}, "Position actual value"},
          {0x606C, 0x00, T::kInteger32, A::kRo, true, {}, {}, "Velocity actual value"},
          {0x6071, 0x00, T::kInteger16, A::kRw, true, -2000, 2000, "Target torque"},
          {0x6076, 0x00, T::kUnsigned32, A::kRw, false, {}, {}, "Motor rated torque"},
          {0x6077, 0x00, T::kInteger16, A::kRo, true, {}, {}, "Torque actual value"},
          {0x6083, 0x00, T::kUnsigned32, A::kRw, true, 1, 4294967295, "Profile acceleration"},
          {0x6084, 0x00, T::kUnsigned32, A::kRw, true, 1, 4294967295, "Profile deceleration"},
          {0x6085, 0x00, T::kUnsigned32, A::kRw, true, 1, 4294967295, "Quick stop deceleration"},
          {0x6098, 0x00, T::kInteger8, A::kRw, true, {}, {}, "Homing method"},
          {0x6099, 0x00, T::kUnsigned8, A::kConst, false, {}, {}, "Highest sub-index supported"},
          {0x6099, 0x01, T::kUnsigned32, A::kRw, true, 1, 50000, "Speed for switch search"},
          {0x6099, 0x02, T::kUnsigned32, A::kRw, true, 1, 50000, "Speed for zero search"},
          {0x609A, 0x00, T::kUnsigned32, A::kRw, true, 1, 4294967295, "Homing acceleration"},
          {0x60A9, 0x00, T::kUnsigned32, A::kRw, false, {}, {}, "SI unit velocity"},
          {0x60C2, 0x00, T::kUnsigned8, A::kConst, false, {}, {}, "Highest sub-index supported"},
          {0x60C2, 0x01, T::kUnsigned8, A::kRw, true, 0, 100, "Interpolation time period value"},
          {0x60C2, 0x02, T::kInteger8, A::kRw, true, {}, {}, "Interpolation time index"},
          {0x60E4, 0x00, T::kUnsigned8, A::kConst, false, {}, {}, "Highest sub-index supported"},
          {0x60E4, 0x01, T::kInteger32, A::kRo, true, {}, {}, "Position actual value sensor 1"},
          {0x60E4, 0x02, T::kInteger32, A::kRo, true, {}, {}, "Position actual value sensor 2"},
          {0x60E4, 0x03, T::kInteger32, A::kRo, true, {}, {}, "Position actual value sensor 3"},
          {0x60FD, 0x00, T::kUnsigned32, A::kRo, true, {}, {}, "Digital inputs"},
          {0x60FF, 0x00, T::kInteger32, A::kRw, true, -100000, 100000, "Target velocity"},
          {0x6502, 0x00, T::kUnsigned32, A::kRo, true, {}, {}, "Supported drive modes"},
          {0x30B0, 0x00, T::kInteger32, A::kRw, true, {}, {}, "Home position"},
          {0x30B1, 0x00, T::kInteger32, A::kRw, false, {}, {}, "Home offset move distance"},
          {0x30B2, 0x00, T::kUnsigned16, A::kRw, true, 0, 30000,
           "Current threshold for homing mode"},
          {0x30D1, 0x00, T::kUnsigned8, A::kRo, false, {}, {}, "Highest sub-index supported"},
          {0x30D1, 0x01, T::kInteger32, A::kRo, true, {}, {}, "Current actual value averaged"},
          {0x30D1, 0x02, T::kInteger32, A::kRo, true, {}, {}, "Current actual value"},
          {0x3160, 0x00, T::kUnsigned8, A::kRo, false, {}, {}, "Highest sub-index supported"},
          {0x3160, 0x01, T::kInteger16, A::kRo, true, {}, {}, "Analog input 1 voltage"},
          {0x3160, 0x02, T::kInteger16, A::kRo, true, {}, {}, "Analog input 2 voltage"},
          {0x3141, 0x00, T::kUnsigned8, A::kRo, false, {}, {}, "Highest sub-index supported"},
          {0x3141, 0x01, T::kUnsigned16, A::kRo, true, {}, {}, "Digital inputs logic state"},
          {0x3141, 0x02, T::kUnsigned16, A::kRw, false, {}, {}, "Digital inputs polarity"},
      },
      12);
  static const canopen::DeviceDescription epos2 = build(
      "built-in: maxon EDS of the EPOS2 70/10, firmware 0x2122", "EPOS2 70/10", 0x64200000,
      0x21220000, "0x2122",
      {
          {0x1000, 0x00, T::kUnsigned32, A::kRo, false, {}, {}, "Device Type"},
          {0x1001, 0x00, T::kUnsigned8, A::kRo, false, {}, {}, "Error Register"},
          {0x1003, 0x00, T::kUnsigned8, A::kRw, false, {}, {}, "Number of Errors"},
          {0x1003, 0x01, T::kUnsigned32, A::kRo, false, {}, {}, "Error History (1)"},
          {0x1003, 0x02, T::kUnsigned32, A::kRo, false, {}, {}, "Error History (2)"},
          {0x1003, 0x03, T::kUnsigned32, A::kRo, false, {}, {}, "Error History (3)"},
          {0x1003, 0x04, T::kUnsigned32, A::kRo, false, {}, {}, "Error History (4)"},
          {0x1003, 0x05, T::kUnsigned32, A::kRo, false, {}, {}, "Error History (5)"},
          {0x1008, 0x00, T::kVisibleString, A::kConst, false, {}, {}, "Manufacturer Device Name"},
          {0x1016, 0x00, T::kUnsigned8, A::kRo, false, {}, {}, "Internal Number of Entries"},
          {0x1016, 0x01, T::kUnsigned32, A::kRw, false, {}, {}, "Consumer 1 Heartbeat Time"},
          {0x1016, 0x02, T::kUnsigned32, A::kRw, false, {}, {}, "Consumer 2 Heartbeat Time"},
          {0x1017, 0x00, T::kUnsigned16, A::kRw, false, {}, {}, "Producer Heartbeat Time"},
          {0x1018, 0x00, T::kUnsigned8, A::kRo, false, {}, {}, "Internal Number of Entries"},
          {0x1018, 0x01, T::kUnsigned32, A::kRo, false, {}, {}, "Vendor ID"},
          {0x1018, 0x02, T::kUnsigned32, A::kRo, false, {}, {}, "Product Code"},
          {0x1018, 0x03, T::kUnsigned32, A::kRo, false, {}, {}, "Revision Number"},
          {0x1018, 0x04, T::kUnsigned32, A::kRo, false, {}, {}, "Serial Number"},
          {0x1400,
           0x00,
           T::kUnsigned8,
           A::kRo,
           false,
           {},
           {},
           "Internal Largest SubIndex Supported"},
          {0x1400, 0x01, T::kUnsigned32, A::kRw, false, {}, {}, "COB-ID used by RxPDO 1"},
          {0x1400, 0x02, T::kUnsigned8, A::kRw, false, {}, {}, "Transmission Type"},
          {0x1401,
           0x00,
           T::kUnsigned8,
           A::kRo,
           false,
           {},
           {},
           "Internal Largest SubIndex Supported"},
          {0x1401, 0x01, T::kUnsigned32, A::kRw, false, {}, {}, "COB-ID used by RxPDO 2"},
          {0x1401, 0x02, T::kUnsigned8, A::kRw, false, {}, {}, "Transmission Type"},
          {0x1402,
           0x00,
           T::kUnsigned8,
           A::kRo,
           false,
           {},
           {},
           "Internal Largest SubIndex Supported"},
          {0x1402, 0x01, T::kUnsigned32, A::kRw, false, {}, {}, "COB-ID used by RxPDO 3"},
          {0x1402, 0x02, T::kUnsigned8, A::kRw, false, {}, {}, "Transmission Type"},
          {0x1403,
           0x00,
           T::kUnsigned8,
           A::kRo,
           false,
           {},
           {},
           "Internal Largest SubIndex Supported"},
          {0x1403, 0x01, T::kUnsigned32, A::kRw, false, {}, {}, "COB-ID used by RxPDO 4"},
          {0x1403, 0x02, T::kUnsigned8, A::kRw, false, {}, {}, "Transmission Type"},
          {0x1600, 0x00, T::kUnsigned8, A::kRw, false, 0, 8,
           "Number of Mapped Application Objects in RxPDO 1"},
          {0x1601, 0x00, T::kUnsigned8, A::kRw, false, 0, 8,
           "Number of Mapped Application Objects in RxPDO 2"},
          {0x1602, 0x00, T::kUnsigned8, A::kRw, false, 0, 8,
           "Number of Mapped Application Objects in RxPDO 3"},
          {0x1603, 0x00, T::kUnsigned8, A::kRw, false, 0, 8,
           "Number of Mapped Application Objects in RxPDO 4"},
          {0x1800,
           0x00,
           T::kUnsigned8,
           A::kRo,
           false,
           {},
           {},
           "Internal Largest SubIndex Supported"},
          {0x1800, 0x01, T::kUnsigned32, A::kRw, false, {}, {}, "COB-ID used by TxPDO 1"},
          {0x1800, 0x02, T::kUnsigned8, A::kRw, false, {}, {}, "Transmission Type"},
          {0x1800, 0x03, T::kUnsigned16, A::kRw, false, {}, {}, "Inhibit Time"},
          {0x1801,
           0x00,
           T::kUnsigned8,
           A::kRo,
           false,
           {},
           {},
           "Internal Largest SubIndex Supported"},
          {0x1801, 0x01, T::kUnsigned32, A::kRw, false, {}, {}, "COB-ID used by TxPDO 2"},
          {0x1801, 0x02, T::kUnsigned8, A::kRw, false, {}, {}, "Transmission Type"},
          {0x1801, 0x03, T::kUnsigned16, A::kRw, false, {}, {}, "Inhibit Time"},
          {0x1802,
           0x00,
           T::kUnsigned8,
           A::kRo,
           false,
           {},
           {},
           "Internal Largest SubIndex Supported"},
          {0x1802, 0x01, T::kUnsigned32, A::kRw, false, {}, {}, "COB-ID used by TxPDO 3"},
          {0x1802, 0x02, T::kUnsigned8, A::kRw, false, {}, {}, "Transmission Type"},
          {0x1802, 0x03, T::kUnsigned16, A::kRw, false, {}, {}, "Inhibit Time"},
          {0x1803,
           0x00,
           T::kUnsigned8,
           A::kRo,
           false,
           {},
           {},
           "Internal Largest SubIndex Supported"},
          {0x1803, 0x01, T::kUnsigned32, A::kRw, false, {}, {}, "COB-ID used by TxPDO 4"},
          {0x1803, 0x02, T::kUnsigned8, A::kRw, false, {}, {}, "Transmission Type"},
          {0x1803, 0x03, T::kUnsigned16, A::kRw, false, {}, {}, "Inhibit Time"},
          {0x1A00, 0x00, T::kUnsigned8, A::kRw, false, 0, 8,
           "Number of Mapped Application Objects in TxPDO 1"},
          {0x1A01, 0x00, T::kUnsigned8, A::kRw, false, 0, 8,
           "Number of Mapped Application Objects in TxPDO 2"},
          {0x1A02, 0x00, T::kUnsigned8, A::kRw, false, 0, 8,
           "Number of Mapped Application Objects in TxPDO 3"},
          {0x1A03, 0x00, T::kUnsigned8, A::kRw, false, 0, 8,
           "Number of Mapped Application Objects in TxPDO 4"},
          {0x6040, 0x00, T::kUnsigned16, A::kRw, true, {}, {}, "Controlword"},
          {0x6041, 0x00, T::kUnsigned16, A::kRo, true, {}, {}, "Statusword"},
          {0x6007, 0x00, T::kInteger16, A::kRw, false, {}, {}, "Abort Connection Option Code"},
          {0x6060, 0x00, T::kInteger8, A::kRw, true, {}, {}, "Modes of Operation"},
          {0x6061, 0x00, T::kInteger8, A::kRo, true, {}, {}, "Modes of Operation Display"},
          {0x6064, 0x00, T::kInteger32, A::kRo, true, {}, {}, "Position Actual Value"},
          {0x606C, 0x00, T::kInteger32, A::kRo, true, {}, {}, "Velocity Actual Value"},
          {0x6078, 0x00, T::kInteger16, A::kRo, true, {}, {}, "Current Actual Value"},
          {0x607C, 0x00, T::kInteger32, A::kRw, true, {}, {}, "Home Offset"},
          {0x6083, 0x00, T::kUnsigned32, A::kRw, true, {}, {}, "Profile Acceleration"},
          {0x6084, 0x00, T::kUnsigned32, A::kRw, true, {}, {}, "Profile Deceleration"},
          {0x6085, 0x00, T::kUnsigned32, A::kRw, true, {}, {}, "QuickStop Deceleration"},
          {0x6098, 0x00, T::kInteger8, A::kRw, true, {}, {}, "Homing Method"},
          {0x6099, 0x00, T::kUnsigned8, A::kConst, false, {}, {}, "Internal Number of Entries"},
          {0x6099, 0x01, T::kUnsigned32, A::kRw, true, {}, {}, "Speed for Switch Search"},
          {0x6099, 0x02, T::kUnsigned32, A::kRw, true, {}, {}, "Speed for Zero Search"},
          {0x609A, 0x00, T::kUnsigned32, A::kRw, true, {}, {}, "Homing Acceleration"},
          {0x60C2, 0x00, T::kUnsigned8, A::kConst, false, {}, {}, "Internal Number of Entries"},
          {0x60C2, 0x01, T::kUnsigned8, A::kRw, false, 1, 1, "Interpolation Time Periode Value"},
          {0x60C2, 0x02, T::kInteger8, A::kRw, false, -3, -3, "Interpolation Time Index"},
          {0x60FF, 0x00, T::kInteger32, A::kRw, true, {}, {}, "Target Velocity"},
          {0x6502, 0x00, T::kUnsigned32, A::kRo, false, {}, {}, "Supported Drive Modes"},
          {0x2080, 0x00, T::kUnsigned16, A::kRw, true, {}, {}, "Current Threshold for Homing Mode"},
          {0x2081, 0x00, T::kInteger32, A::kRw, true, {}, {}, "Home Position"},
          {0x207C, 0x00, T::kUnsigned8, A::kRo, false, {}, {}, "Internal Number of Entries"},
          {0x207C, 0x01, T::kInteger16, A::kRo, true, {}, {}, "Analog Input 1"},
          {0x207C, 0x02, T::kInteger16, A::kRo, true, {}, {}, "Analog Input 2"},
          {0x2071, 0x00, T::kUnsigned8, A::kRo, false, {}, {}, "Internal Number of Entries"},
          {0x2071,
           0x01,
           T::kUnsigned16,
           A::kRo,
           true,
           {},
           {},
           "Digital Input Functionalities State"},
          {0x2071,
           0x02,
           T::kUnsigned16,
           A::kRw,
           false,
           {},
           {},
           "Digital Input Functionalities Mask"},
          {0x2071,
           0x03,
           T::kUnsigned16,
           A::kRw,
           false,
           {},
           {},
           "Digital Input Functionalities Polarity"},
          {0x2071,
           0x04,
           T::kUnsigned16,
           A::kRw,
           false,
           {},
           {},
           "Digital Input Functionalities Execution Mask"},
      },
      8);
  return device == config::EposDevice::kEpos4 ? epos4 : epos2;
}

std::shared_ptr<const canopen::DeviceDescription> drive_description(const config::EposOptions& o) {
  if (o.device_description.empty()) {
    // The tables live as long as the program: a non-owning pointer.
    return {&builtin_description(o.device), [](const canopen::DeviceDescription*) {}};
  }
  return std::make_shared<const canopen::DeviceDescription>(canopen::parse_device_description(
      o.device_description, static_cast<std::uint8_t>(o.node_id)));
}

}  // namespace seactl::hal::epos
