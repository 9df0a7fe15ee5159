#include "seactl/hal/canopen/frames.h"

namespace seactl::hal::canopen {

namespace {
bool plain_standard(const Frame& f) {
  return (f.can_id & (CAN_ERR_FLAG | CAN_RTR_FLAG | CAN_EFF_FLAG)) == 0 && f.len <= CAN_MAX_DLEN;
}
}  // namespace

CobId classify(const Frame& f) {
  if (!plain_standard(f)) return {};
  const canid_t id = f.can_id & CAN_SFF_MASK;
  if (id == kNmtId) return {Function::kNmt, 0};
  if (id == kSyncId) return {Function::kSync, 0};
  const auto node = static_cast<std::uint8_t>(id & 0x7F);
  if (node == 0) return {};
  switch (id & 0x780) {
    case 0x080:
      return {Function::kEmcy, node};
    case 0x180:
      return {Function::kTpdo1, node};
    case 0x280:
      return {Function::kTpdo2, node};
    case 0x380:
      return {Function::kTpdo3, node};
    case 0x480:
      return {Function::kTpdo4, node};
    case 0x200:
      return {Function::kRpdo1, node};
    case 0x300:
      return {Function::kRpdo2, node};
    case 0x400:
      return {Function::kRpdo3, node};
    case 0x500:
      return {Function::kRpdo4, node};
    case 0x580:
      return {Function::kSdoTx, node};
    case 0x600:
      return {Function::kSdoRx, node};
    case 0x700:
      return {Function::kHeartbeat, node};
    default:
      return {};
  }
}

std::string_view to_string(NmtCommand c) {
  switch (c) {
    case NmtCommand::kStart:
      return "start";
    case NmtCommand::kStop:
      return "stop";
    case NmtCommand::kEnterPreOperational:
      return "enter pre-operational";
    case NmtCommand::kResetNode:
      return "reset node";
    case NmtCommand::kResetCommunication:
      return "reset communication";
  }
  return "unknown";
}

std::string_view to_string(NmtState s) {
  switch (s) {
    case NmtState::kBootUp:
      return "boot-up";
    case NmtState::kStopped:
      return "stopped";
    case NmtState::kOperational:
      return "operational";
    case NmtState::kPreOperational:
      return "pre-operational";
  }
  return "unknown";
}

Frame encode_nmt(NmtCommand command, std::uint8_t node) {
  Frame f{};
  f.can_id = kNmtId;
  f.len = 2;
  f.data[0] = static_cast<std::uint8_t>(command);
  f.data[1] = node;
  return f;
}

std::optional<NmtMessage> decode_nmt(const Frame& f) {
  if (!plain_standard(f) || (f.can_id & CAN_SFF_MASK) != kNmtId || f.len != 2) return {};
  switch (f.data[0]) {
    case 0x01:
    case 0x02:
    case 0x80:
    case 0x81:
    case 0x82:
      if (f.data[1] > 127) return {};
      return NmtMessage{static_cast<NmtCommand>(f.data[0]), f.data[1]};
    default:
      return {};
  }
}

Frame encode_sync() {
  Frame f{};
  f.can_id = kSyncId;
  f.len = 0;
  return f;
}

bool is_sync(const Frame& f) {
  // A SYNC may carry a 1-byte counter (CiA 301 7.2.5); both are SYNC.
  return plain_standard(f) && (f.can_id & CAN_SFF_MASK) == kSyncId && f.len <= 1;
}

Frame encode_heartbeat(std::uint8_t node, NmtState state) {
  Frame f{};
  f.can_id = kHeartbeatBase + node;
  f.len = 1;
  f.data[0] = static_cast<std::uint8_t>(state);
  return f;
}

std::optional<Heartbeat> decode_heartbeat(const Frame& f) {
  const CobId c = classify(f);
  if (c.function != Function::kHeartbeat || f.len != 1) return {};
  const std::uint8_t s = f.data[0] & 0x7F;  // bit 7 is the node-guarding toggle
  switch (s) {
    case 0x00:
    case 0x04:
    case 0x05:
    case 0x7F:
      return Heartbeat{c.node, static_cast<NmtState>(s)};
    default:
      return {};
  }
}

Frame encode_emcy(const Emcy& e) {
  Frame f{};
  f.can_id = kEmcyBase + e.node;
  f.len = 8;
  put_u16(f.data, e.error_code);
  f.data[2] = e.error_register;
  for (std::size_t i = 0; i < 5; ++i) f.data[3 + i] = e.manufacturer[i];
  return f;
}

std::optional<Emcy> decode_emcy(const Frame& f) {
  const CobId c = classify(f);
  if (c.function != Function::kEmcy || f.len != 8) return {};
  Emcy e;
  e.node = c.node;
  e.error_code = get_u16(f.data);
  e.error_register = f.data[2];
  for (std::size_t i = 0; i < 5; ++i) e.manufacturer[i] = f.data[3 + i];
  return e;
}

std::string_view emcy_name(std::uint16_t code) {
  switch (code) {
    case 0x0000:
      return "no error (error reset)";
    case 0x1000:
      return "generic error";
    case 0x1080:
      return "generic initialization error";
    case 0x1090:
      return "firmware incompatibility error";
    case 0x2310:
      return "overcurrent error";
    case 0x2320:
      return "power stage protection error";
    case 0x3210:
      return "overvoltage error";
    case 0x3220:
      return "undervoltage error";
    case 0x4210:
      return "thermal overload error";
    case 0x5113:
      return "logic supply voltage too low error";
    case 0x5114:
      return "logic supply voltage too high error";
    case 0x6100:
      return "internal software error";
    case 0x6320:
      return "software parameter error";
    case 0x7320:
      return "position sensor error";
    case 0x7380:
      return "position sensor breach error";
    case 0x7390:
      return "Hall sensor error";
    case 0x8110:
      return "CAN overrun error (objects lost)";
    case 0x8111:
      return "CAN overrun error";
    case 0x8120:
      return "CAN passive mode error";
    case 0x8130:
      return "heartbeat error (life guard)";
    case 0x8150:
      return "CAN transmit COB-ID collision";
    case 0x81FD:
      return "CAN bus off";
    case 0x81FE:
      return "CAN Rx queue overflow";
    case 0x81FF:
      return "CAN Tx queue overflow";
    case 0x8210:
      return "CAN PDO length error";
    case 0x8250:
      return "RPDO timeout";
    case 0x8611:
      return "following error";
    case 0x8A80:
      return "sensor 1 (encoder) error";
    case 0xFF01:
      return "hardware error";
    case 0xFF02:
      return "PDO mapping error (EPOS: serial data stream)";
    default:
      break;
  }
  switch (code & 0xF000) {
    case 0x1000:
      return "generic error class 0x1xxx";
    case 0x2000:
      return "current error class 0x2xxx";
    case 0x3000:
      return "voltage error class 0x3xxx";
    case 0x4000:
      return "temperature error class 0x4xxx";
    case 0x5000:
      return "device hardware error class 0x5xxx";
    case 0x6000:
      return "device software error class 0x6xxx";
    case 0x7000:
      return "additional modules error class 0x7xxx";
    case 0x8000:
      return "monitoring error class 0x8xxx";
    case 0x9000:
      return "external error class 0x9xxx";
    case 0xF000:
      return "additional functions / device specific error class 0xFxxx";
    default:
      return "unknown error code";
  }
}

std::string_view sdo_abort_name(std::uint32_t code) {
  switch (code) {
    case 0x05030000:
      return "toggle bit not alternated";
    case 0x05040000:
      return "SDO protocol timed out";
    case 0x05040001:
      return "client/server command specifier not valid or unknown";
    case 0x05040002:
      return "invalid block size";
    case 0x05040003:
      return "invalid sequence number";
    case 0x05040004:
      return "CRC error";
    case 0x05040005:
      return "out of memory";
    case 0x06010000:
      return "unsupported access to an object";
    case 0x06010001:
      return "attempt to read a write-only object";
    case 0x06010002:
      return "attempt to write a read-only object";
    case 0x06020000:
      return "object does not exist in the object dictionary";
    case 0x06040041:
      return "object cannot be mapped to the PDO";
    case 0x06040042:
      return "number and length of mapped objects exceed the PDO length";
    case 0x06040043:
      return "general parameter incompatibility";
    case 0x06040047:
      return "general internal incompatibility in the device";
    case 0x06060000:
      return "access failed due to a hardware error";
    case 0x06070010:
      return "data type does not match, length of service parameter does not match";
    case 0x06070012:
      return "data type does not match, length of service parameter too high";
    case 0x06070013:
      return "data type does not match, length of service parameter too low";
    case 0x06090011:
      return "sub-index does not exist";
    case 0x06090030:
      return "value range of parameter exceeded";
    case 0x06090031:
      return "value of parameter written too high";
    case 0x06090032:
      return "value of parameter written too low";
    case 0x06090036:
      return "maximum value is less than minimum value";
    case 0x08000000:
      return "general error";
    case 0x08000020:
      return "data cannot be transferred or stored to the application";
    case 0x08000021:
      return "data cannot be transferred because of local control";
    case 0x08000022:
      return "data cannot be transferred because of the present device state";
    case 0x0F00FFC0:
      return "EPOS: device is in wrong NMT state";
    case 0x0F00FFBF:
      return "EPOS: illegal command";
    case 0x0F00FFBE:
      return "EPOS: password incorrect";
    case 0x0F00FFBC:
      return "EPOS: device not in service mode";
    case 0x0F00FFB9:
      return "EPOS: error Node-ID";
    default:
      return "unknown abort code";
  }
}

std::optional<SdoMessage> decode_sdo(const Frame& f, bool from_client) {
  if (!plain_standard(f) || f.len != 8) return {};
  const std::uint8_t b = f.data[0];
  const unsigned cs = b >> 5;
  SdoMessage m;
  const auto multiplexer = [&] {
    m.index = get_u16(f.data + 1);
    m.subindex = f.data[3];
  };
  if (cs == 4) {
    m.kind = SdoMessage::Kind::kAbort;
    multiplexer();
    m.abort_code = get_u32(f.data + 4);
    return m;
  }
  // Initiate (download request from the client, upload response from the server): same layout.
  const auto initiate = [&](SdoMessage::Kind k) {
    m.kind = k;
    multiplexer();
    m.expedited = (b & 0x02) != 0;
    m.size_indicated = (b & 0x01) != 0;
    if (m.expedited) {
      m.size = m.size_indicated ? 4u - ((b >> 2) & 0x03) : 4u;
      m.data_len = static_cast<std::uint8_t>(m.size);
      for (std::size_t i = 0; i < 4; ++i) m.data[i] = f.data[4 + i];
    } else {
      m.size = m.size_indicated ? get_u32(f.data + 4) : 0;
    }
  };
  const auto segment = [&](SdoMessage::Kind k) {
    m.kind = k;
    m.toggle = (b & 0x10) != 0;
    m.last = (b & 0x01) != 0;
    m.data_len = static_cast<std::uint8_t>(7 - ((b >> 1) & 0x07));
    for (std::size_t i = 0; i < 7; ++i) m.data[i] = f.data[1 + i];
  };
  if (from_client) {
    switch (cs) {
      case 0:
        segment(SdoMessage::Kind::kDownloadSegment);
        return m;
      case 1:
        initiate(SdoMessage::Kind::kInitiateDownload);
        return m;
      case 2:
        m.kind = SdoMessage::Kind::kInitiateUpload;
        multiplexer();
        return m;
      case 3:
        m.kind = SdoMessage::Kind::kUploadSegmentReq;
        m.toggle = (b & 0x10) != 0;
        return m;
      default:
        return {};  // block transfers (5, 6) are not supported
    }
  }
  switch (cs) {
    case 0:
      segment(SdoMessage::Kind::kUploadSegmentResp);
      return m;
    case 1:
      m.kind = SdoMessage::Kind::kDownloadSegmentAck;
      m.toggle = (b & 0x10) != 0;
      return m;
    case 2:
      initiate(SdoMessage::Kind::kInitiateUploadResp);
      return m;
    case 3:
      m.kind = SdoMessage::Kind::kInitiateDownloadAck;
      multiplexer();
      return m;
    default:
      return {};
  }
}

Frame encode_sdo(canid_t id, const SdoMessage& m) {
  Frame f{};
  f.can_id = id;
  f.len = 8;
  std::uint8_t* d = f.data;
  const auto multiplexer = [&] {
    put_u16(d + 1, m.index);
    d[3] = m.subindex;
  };
  const auto initiate = [&](std::uint8_t cs) {
    multiplexer();
    if (m.expedited) {
      const std::uint32_t n = m.size > 4 ? 4 : m.size;
      // n = 0 cannot be indicated (the field holds 4 - n in two bits): size unspecified then.
      d[0] = n == 0 ? static_cast<std::uint8_t>((cs << 5) | 0x02)
                    : static_cast<std::uint8_t>((cs << 5) | ((4 - n) << 2) | 0x03);
      for (std::size_t i = 0; i < n; ++i) d[4 + i] = m.data[i];
    } else {
      d[0] = static_cast<std::uint8_t>((cs << 5) | (m.size_indicated ? 0x01 : 0x00));
      if (m.size_indicated) put_u32(d + 4, m.size);
    }
  };
  const auto segment = [&] {
    const std::uint8_t n = m.data_len > 7 ? 7 : m.data_len;
    d[0] = static_cast<std::uint8_t>((m.toggle ? 0x10 : 0) | ((7 - n) << 1) | (m.last ? 1 : 0));
    for (std::size_t i = 0; i < n; ++i) d[1 + i] = m.data[i];
  };
  switch (m.kind) {
    case SdoMessage::Kind::kInitiateDownload:
      initiate(1);
      break;
    case SdoMessage::Kind::kDownloadSegment:
      segment();
      break;
    case SdoMessage::Kind::kInitiateUpload:
      d[0] = 0x40;
      multiplexer();
      break;
    case SdoMessage::Kind::kUploadSegmentReq:
      d[0] = static_cast<std::uint8_t>(0x60 | (m.toggle ? 0x10 : 0));
      break;
    case SdoMessage::Kind::kInitiateDownloadAck:
      d[0] = 0x60;
      multiplexer();
      break;
    case SdoMessage::Kind::kDownloadSegmentAck:
      d[0] = static_cast<std::uint8_t>(0x20 | (m.toggle ? 0x10 : 0));
      break;
    case SdoMessage::Kind::kInitiateUploadResp:
      initiate(2);
      break;
    case SdoMessage::Kind::kUploadSegmentResp:
      segment();
      break;
    case SdoMessage::Kind::kAbort:
      d[0] = 0x80;
      multiplexer();
      put_u32(d + 4, m.abort_code);
      break;
  }
  return f;
}

}  // namespace seactl::hal::canopen
