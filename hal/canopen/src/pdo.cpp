#include "seactl/hal/canopen/pdo.h"

#include <cstdio>
#include <stdexcept>

#include "seactl/hal/canopen/sdo_client.h"

namespace seactl::hal::canopen {

std::size_t PdoConfig::bytes() const {
  std::size_t bits = 0;
  for (const PdoEntry& e : entries) bits += e.bits;
  return (bits + 7) / 8;
}

std::vector<SdoWrite> pdo_writes(const PdoConfig& pdo) {
  if (pdo.bytes() > 8 || pdo.number < 1 || pdo.number > 4) {
    throw std::invalid_argument("PDO " + std::to_string(pdo.number) + ": mapping of " +
                                std::to_string(pdo.bytes()) + " bytes (at most 8, number 1..4)");
  }
  const std::uint16_t comm = pdo.communication_index();
  const std::uint16_t map = pdo.mapping_index();
  const std::string name = std::string(pdo.transmit ? "TPDO" : "RPDO") + std::to_string(pdo.number);
  std::vector<SdoWrite> w;
  w.push_back({comm, 1, 4, pdo.cob_id | 0x80000000u, name + " invalid while it is mapped"});
  w.push_back({map, 0, 1, 0, name + " mapping cleared"});
  for (std::size_t i = 0; i < pdo.entries.size(); ++i) {
    const PdoEntry& e = pdo.entries[i];
    w.push_back({map, static_cast<std::uint8_t>(i + 1), 4, e.mapping_word(),
                 name + " entry " + std::to_string(i + 1) + ": " +
                     object_name(e.index, e.subindex) + ", " + std::to_string(e.bits) + " bits"});
  }
  w.push_back({map, 0, 1, static_cast<std::uint32_t>(pdo.entries.size()), name + " entry count"});
  w.push_back({comm, 2, 1, pdo.transmission_type,
               name + " transmission type " + std::to_string(pdo.transmission_type) +
                   (pdo.transmission_type == 1 ? " (every SYNC)" : "")});
  if (pdo.transmit) {
    w.push_back({comm, 3, 2, pdo.inhibit_time,
                 name + " inhibit time " + std::to_string(pdo.inhibit_time) + " x 100 us"});
  }
  w.push_back({comm, 1, 4, pdo.cob_id, name + " valid, COB-ID 0x" + [&] {
                 char b[8];
                 std::snprintf(b, sizeof(b), "%03X", static_cast<unsigned>(pdo.cob_id));
                 return std::string(b);
               }()});
  return w;
}

SdoWrite disable_pdo_write(bool transmit, int number, canid_t default_cob_id) {
  const auto comm = static_cast<std::uint16_t>((transmit ? 0x1800 : 0x1400) + number - 1);
  return {comm, 1, 4, default_cob_id | 0x80000000u,
          std::string(transmit ? "TPDO" : "RPDO") + std::to_string(number) + " unused: invalid"};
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
