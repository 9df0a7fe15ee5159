#pragma once

// CANopen (CiA 301) frames as pure functions: the predefined connection set's COB-IDs, NMT,
// SYNC, heartbeat, EMCY and SDO. Encoders never fail; decoders return nullopt for a frame that
// is not what they decode (wrong COB-ID, length, RTR, error frame) and never read past len.

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

#include "seactl/hal/can/can_bus.h"

namespace seactl::hal::canopen {

using can::Frame;

constexpr canid_t kNmtId = 0x000;
constexpr canid_t kSyncId = 0x080;
constexpr canid_t kEmcyBase = 0x080;
constexpr canid_t kTpdoBase[4] = {0x180, 0x280, 0x380, 0x480};
constexpr canid_t kRpdoBase[4] = {0x200, 0x300, 0x400, 0x500};
constexpr canid_t kSdoTxBase = 0x580;  ///< server -> client
constexpr canid_t kSdoRxBase = 0x600;  ///< client -> server
constexpr canid_t kHeartbeatBase = 0x700;

/// A node-ID is 1..127.
constexpr bool valid_node_id(unsigned id) { return id >= 1 && id <= 127; }

/// Function of a COB-ID in the predefined connection set.
enum class Function : std::uint8_t {
  kNmt,
  kSync,
  kEmcy,
  kTpdo1,
  kTpdo2,
  kTpdo3,
  kTpdo4,
  kRpdo1,
  kRpdo2,
  kRpdo3,
  kRpdo4,
  kSdoTx,
  kSdoRx,
  kHeartbeat,
  kOther,
};
struct CobId {
  Function function = Function::kOther;
  std::uint8_t node = 0;  ///< 0 for NMT and SYNC
};
/// What a data frame is, by its 11-bit identifier. Extended, RTR and error frames are kOther.
CobId classify(const Frame& f);

// ---- NMT ----
enum class NmtCommand : std::uint8_t {
  kStart = 0x01,
  kStop = 0x02,
  kEnterPreOperational = 0x80,
  kResetNode = 0x81,
  kResetCommunication = 0x82,
};
std::string_view to_string(NmtCommand c);
/// Node 0 addresses every node.
Frame encode_nmt(NmtCommand command, std::uint8_t node);
struct NmtMessage {
  NmtCommand command;
  std::uint8_t node;
};
std::optional<NmtMessage> decode_nmt(const Frame& f);

/// The NMT state a heartbeat reports.
enum class NmtState : std::uint8_t {
  kBootUp = 0x00,
  kStopped = 0x04,
  kOperational = 0x05,
  kPreOperational = 0x7F,
};
std::string_view to_string(NmtState s);

// ---- SYNC ----
Frame encode_sync();
bool is_sync(const Frame& f);

// ---- Heartbeat (and the boot-up message, state 0) ----
Frame encode_heartbeat(std::uint8_t node, NmtState state);
struct Heartbeat {
  std::uint8_t node;
  NmtState state;
};
std::optional<Heartbeat> decode_heartbeat(const Frame& f);

// ---- EMCY ----
struct Emcy {
  std::uint8_t node = 0;
  std::uint16_t error_code = 0;  ///< 0x0000: error reset / no error
  std::uint8_t error_register = 0;
  std::array<std::uint8_t, 5> manufacturer{};
};
Frame encode_emcy(const Emcy& e);
std::optional<Emcy> decode_emcy(const Frame& f);
/// The EPOS2/EPOS4 name of an EMCY error code (firmware specification, "Error codes"); the
/// CiA 301 class name for a code it does not know ("generic error class 0x8xxx: monitoring").
std::string_view emcy_name(std::uint16_t error_code);

// ---- SDO (CiA 301 7.2.4) ----
/// The SDO abort codes of CiA 301 table 22 (and EPOS's 0x0F00FFxx), by name.
std::string_view sdo_abort_name(std::uint32_t code);
namespace sdo_abort {
constexpr std::uint32_t kToggle = 0x05030000;
constexpr std::uint32_t kTimeout = 0x05040000;
constexpr std::uint32_t kCommandSpecifier = 0x05040001;
constexpr std::uint32_t kUnsupportedAccess = 0x06010000;
constexpr std::uint32_t kWriteOnly = 0x06010001;
constexpr std::uint32_t kReadOnly = 0x06010002;
constexpr std::uint32_t kNoObject = 0x06020000;
constexpr std::uint32_t kNotMappable = 0x06040041;
constexpr std::uint32_t kPdoLength = 0x06040042;
constexpr std::uint32_t kGeneral = 0x08000000;
constexpr std::uint32_t kTypeLength = 0x06070010;
constexpr std::uint32_t kTooLong = 0x06070012;
constexpr std::uint32_t kTooShort = 0x06070013;
constexpr std::uint32_t kNoSubindex = 0x06090011;
constexpr std::uint32_t kValueRange = 0x06090030;
constexpr std::uint32_t kValueTooHigh = 0x06090031;
constexpr std::uint32_t kValueTooLow = 0x06090032;
constexpr std::uint32_t kDeviceState = 0x08000022;
}  // namespace sdo_abort

/// An SDO frame's meaning, both directions (ccs for requests, scs for responses).
struct SdoMessage {
  enum class Kind : std::uint8_t {
    // client -> server
    kInitiateDownload,  ///< ccs 1: expedited (data in `data`, `size` bytes) or segmented
    kDownloadSegment,   ///< ccs 0
    kInitiateUpload,    ///< ccs 2
    kUploadSegmentReq,  ///< ccs 3
    // server -> client
    kInitiateDownloadAck,  ///< scs 3
    kDownloadSegmentAck,   ///< scs 1
    kInitiateUploadResp,   ///< scs 2: expedited or segmented
    kUploadSegmentResp,    ///< scs 0
    // both
    kAbort,  ///< cs 4
  };
  Kind kind = Kind::kAbort;
  std::uint16_t index = 0;
  std::uint8_t subindex = 0;
  bool expedited = false;
  bool size_indicated = false;
  std::uint32_t size = 0;     ///< expedited: bytes in data; segmented initiate: total size
  bool toggle = false;        ///< segments
  bool last = false;          ///< segments: c bit (no more segments)
  std::uint8_t data_len = 0;  ///< bytes of `data` that are meaningful
  std::array<std::uint8_t, 7> data{};
  std::uint32_t abort_code = 0;
};

/// Decodes an SDO payload of a frame whose COB-ID is 0x580+n or 0x600+n, as a request
/// (`from_client`) or a response. nullopt: not 8 bytes, or a reserved command specifier.
std::optional<SdoMessage> decode_sdo(const Frame& f, bool from_client);
/// Encodes `m` on COB-ID `id` (0x600+n for requests, 0x580+n for responses).
Frame encode_sdo(canid_t id, const SdoMessage& m);

// Little-endian helpers (CANopen is little-endian on the wire).
inline std::uint16_t get_u16(const std::uint8_t* p) {
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}
inline std::uint32_t get_u32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}
inline void put_u16(std::uint8_t* p, std::uint16_t v) {
  p[0] = static_cast<std::uint8_t>(v);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}
inline void put_u32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}

}  // namespace seactl::hal::canopen
