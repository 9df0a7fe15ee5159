#include "seactl/hal/canopen/pdo.h"

#include <stdexcept>

#include "seactl/hal/canopen/sdo_client.h"

namespace seactl::hal::canopen {

std::size_t PdoConfig::bytes() const {
  std::size_t bits = 0;
  for (const PdoEntry& e : entries) bits += e.bits;
  return (bits + 7) / 8;
}

void write_pdo(SdoClient& sdo, const PdoConfig& pdo) {
  if (pdo.bytes() > 8 || pdo.number < 1 || pdo.number > 4) {
    throw std::invalid_argument("PDO " + std::to_string(pdo.number) + ": mapping of " +
                                std::to_string(pdo.bytes()) + " bytes (at most 8, number 1..4)");
  }
  const std::uint16_t comm = pdo.communication_index();
  const std::uint16_t map = pdo.mapping_index();
  sdo.download_u32(comm, 1, pdo.cob_id | 0x80000000u);
  sdo.download_u8(map, 0, 0);
  for (std::size_t i = 0; i < pdo.entries.size(); ++i) {
    sdo.download_u32(map, static_cast<std::uint8_t>(i + 1), pdo.entries[i].mapping_word());
  }
  sdo.download_u8(map, 0, static_cast<std::uint8_t>(pdo.entries.size()));
  sdo.download_u8(comm, 2, pdo.transmission_type);
  sdo.download_u32(comm, 1, pdo.cob_id);
}

void disable_pdo(SdoClient& sdo, bool transmit, int number, canid_t default_cob_id) {
  const auto comm = static_cast<std::uint16_t>((transmit ? 0x1800 : 0x1400) + number - 1);
  sdo.download_u32(comm, 1, default_cob_id | 0x80000000u);
}

int frame_bits(std::size_t bytes, bool worst_case_stuffing) {
  const int n = static_cast<int>(bytes > 8 ? 8 : bytes);
  const int stuffed = 34 + 8 * n;    // SOF, identifier, RTR, IDE, r0, DLC, data, CRC
  const int nominal = stuffed + 13;  // CRC delimiter, ACK slot and delimiter, EOF 7, IFS 3
  return worst_case_stuffing ? nominal + (stuffed - 1) / 4 : nominal;
}

BusLoad cycle_bus_load(std::span<const PdoConfig> pdos, double period, double bitrate) {
  BusLoad l;
  l.frames = 1;  // SYNC
  l.bits_nominal = frame_bits(0, false);
  l.bits_worst_case = frame_bits(0, true);
  for (const PdoConfig& p : pdos) {
    ++l.frames;
    l.bits_nominal += frame_bits(p.bytes(), false);
    l.bits_worst_case += frame_bits(p.bytes(), true);
  }
  const double bits_per_period = bitrate * period;
  l.load_nominal = l.bits_nominal / bits_per_period;
  l.load_worst_case = l.bits_worst_case / bits_per_period;
  return l;
}

void pack(std::uint8_t* data, std::size_t offset, std::uint32_t value, std::size_t bytes) {
  for (std::size_t i = 0; i < bytes; ++i)
    data[offset + i] = static_cast<std::uint8_t>(value >> (8 * i));
}

std::uint32_t unpack(const std::uint8_t* data, std::size_t offset, std::size_t bytes) {
  std::uint32_t v = 0;
  for (std::size_t i = 0; i < bytes; ++i) v |= std::uint32_t{data[offset + i]} << (8 * i);
  return v;
}

}  // namespace seactl::hal::canopen
