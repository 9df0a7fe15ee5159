#pragma once

// PDOs (CiA 301 7.2.2): a mapping written by SDO at configure time, and the frame and bit
// counts of a layout for the bus-load report.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "seactl/hal/canopen/frames.h"
#include "seactl/hal/canopen/sdo_plan.h"

namespace seactl::hal::canopen {

class SdoClient;

struct PdoEntry {
  std::uint16_t index = 0;
  std::uint8_t subindex = 0;
  std::uint8_t bits = 0;  ///< 8, 16 or 32
  std::uint32_t mapping_word() const {
    return (std::uint32_t{index} << 16) | (std::uint32_t{subindex} << 8) | bits;
  }
};

struct PdoConfig {
  bool transmit = false;  ///< TPDO (drive -> master) or RPDO
  int number = 1;         ///< 1..4
  canid_t cob_id = 0;
  /// 1: synchronous, every SYNC (TPDO: sampled at the SYNC; RPDO: applied at the next SYNC).
  std::uint8_t transmission_type = 1;
  std::vector<PdoEntry> entries;
  /// TPDO only: the minimum time between two transmissions (0x18xx:03) [100 us]. 0 for a PDO
  /// sent on every SYNC: a device's default (maxon: 10 = 1 ms) would hold back a TPDO whose
  /// SYNC came early by the loop's jitter.
  std::uint16_t inhibit_time = 0;

  std::uint16_t communication_index() const {
    return static_cast<std::uint16_t>((transmit ? 0x1800 : 0x1400) + number - 1);
  }
  std::uint16_t mapping_index() const {
    return static_cast<std::uint16_t>((transmit ? 0x1A00 : 0x1600) + number - 1);
  }
  /// Bytes the mapping fills (at most 8).
  std::size_t bytes() const;
};

/// The SDO writes of `pdo` in CiA 301's order: invalidate (COB-ID bit 31), zero the mapping
/// count, the entries, the count, the transmission type, a TPDO's inhibit time, then the valid
/// COB-ID. Throws std::invalid_argument for a mapping over 8 bytes or a number outside 1..4.
std::vector<SdoWrite> pdo_writes(const PdoConfig& pdo);
/// The write that invalidates PDO `number` (bit 31 of its COB-ID): neither sent nor received.
SdoWrite disable_pdo_write(bool transmit, int number, canid_t default_cob_id);

/// Bits on the wire of one classic CAN data frame with an 11-bit identifier and `bytes` data
/// bytes: 47 + 8n without stuff bits; `worst_case_stuffing` adds the most the 34 + 8n stuffed
/// bits can need, floor((34 + 8n - 1) / 4) (ISO 11898-1: a stuff bit after 5 equal bits, and a
/// stuff bit counts toward the next run).
int frame_bits(std::size_t bytes, bool worst_case_stuffing);

/// Frames and bits of one control cycle, and the load they make at `bitrate`.
struct BusLoad {
  int frames = 0;
  int bits_nominal = 0;
  int bits_worst_case = 0;
  double load_nominal = 0.0;  ///< fraction of the bus time, 0..1
  double load_worst_case = 0.0;
};
/// One SYNC plus every PDO of `pdos` once per period `period` [s] at `bitrate` [bit/s].
BusLoad cycle_bus_load(std::span<const PdoConfig> pdos, double period, double bitrate);

/// Packs/unpacks little-endian values of a mapping into/from a frame payload.
void pack(std::uint8_t* data, std::size_t offset, std::uint32_t value, std::size_t bytes);
std::uint32_t unpack(const std::uint8_t* data, std::size_t offset, std::size_t bytes);

}  // namespace seactl::hal::canopen
