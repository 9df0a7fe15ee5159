#pragma once

#include <linux/can.h>
#include <linux/can/error.h>

#include <cstdint>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace seactl::hal::can {

/// The frame is SocketCAN's own (`struct can_frame` of <linux/can.h>) on every backend, so that
/// what is tested over the unix hub is byte for byte what goes to the kernel.
using Frame = ::can_frame;

/// What a bus call returns; never throws in the loop.
enum class BusStatus : std::uint8_t {
  kOk,
  kTimeout,     ///< no frame within the timeout (0: nothing queued)
  kWouldBlock,  ///< the transmit queue is full: the frame was not sent
  kClosed,      ///< the peer (hub) went away
  kError,       ///< a system call failed (errno in BusErrorState::last_errno)
};

constexpr std::string_view to_string(BusStatus s) {
  switch (s) {
    case BusStatus::kOk:
      return "ok";
    case BusStatus::kTimeout:
      return "timeout";
    case BusStatus::kWouldBlock:
      return "transmit queue full";
    case BusStatus::kClosed:
      return "bus closed";
    case BusStatus::kError:
      return "bus error";
  }
  return "unknown";
}

/// The controller's error state as the error frames report it (CAN_ERR_CRTL, CAN_ERR_BUSOFF).
struct BusErrorState {
  bool bus_off = false;
  bool error_passive = false;  ///< rx or tx error counter above 127
  bool error_warning = false;  ///< rx or tx error counter above 95
  std::uint64_t error_frames = 0;
  std::uint64_t tx_dropped = 0;        ///< writes refused with kWouldBlock
  std::uint32_t last_error_class = 0;  ///< can_id & CAN_ERR_MASK of the last error frame
  int last_errno = 0;
};

/// A frame as received: the frame and the time it was received (kernel timestamp,
/// CLOCK_REALTIME, from SO_TIMESTAMPNS; 0 when the kernel gave none).
struct Received {
  Frame frame{};
  std::int64_t timestamp_ns = 0;
};

struct BusOptions {
  /// Receive filters as SocketCAN's CAN_RAW_FILTER: a frame passes if (id & mask) ==
  /// (filter.id & mask) for any filter (CAN_INV_FILTER inverts one). Empty: everything passes.
  std::vector<can_filter> filters;
  /// Error classes to receive as error frames (CAN_RAW_ERR_FILTER); 0: none.
  can_err_mask_t error_mask =
      CAN_ERR_TX_TIMEOUT | CAN_ERR_CRTL | CAN_ERR_BUSOFF | CAN_ERR_BUSERROR | CAN_ERR_RESTARTED;
};

/// A CAN bus endpoint with SocketCAN's semantics: one frame per read and write, receive
/// filters, error frames folded into error_state(), a file descriptor to poll.
/// read() with timeout 0 and write() never block and allocate nothing (real-time safe).
class CanBus {
 public:
  virtual ~CanBus() = default;
  CanBus(const CanBus&) = delete;
  CanBus& operator=(const CanBus&) = delete;

  /// The next data or remote frame that passes the filters. Error frames are consumed here,
  /// update error_state() and are returned too (can_id has CAN_ERR_FLAG) so the caller sees them.
  /// timeout_ms: 0 = do not wait, < 0 = wait forever.
  virtual BusStatus read(Received& out, int timeout_ms) = 0;
  /// Queues one frame; never waits.
  virtual BusStatus write(const Frame& frame) = 0;
  /// The descriptor that becomes readable when a frame is queued.
  virtual int poll_fd() const = 0;
  virtual const BusErrorState& error_state() const = 0;
  /// "unix:/run/seactl/can0.sock", "socketcan:can0".
  virtual const std::string& name() const = 0;

 protected:
  CanBus() = default;
};

/// A bus that cannot be opened, named: "socketcan:can0: no such interface".
class BusError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Opens `spec`: "unix:PATH" (a client of a CanHub) or "socketcan:IFACE". Throws BusError.
std::unique_ptr<CanBus> open_bus(std::string_view spec, const BusOptions& options);
std::unique_ptr<CanBus> open_bus(std::string_view spec);

/// True if `spec` has one of the two forms (for configuration checks); does not open it.
bool valid_bus_spec(std::string_view spec);

/// SocketCAN's filter rule, shared by the unix backend (the kernel applies it for socketcan).
bool passes_filters(std::span<const can_filter> filters, canid_t id);

/// Folds one error frame into `state` (CAN_ERR_BUSOFF, CAN_ERR_CRTL passive/warning levels,
/// CAN_ERR_RESTARTED clears bus-off). Pure.
void apply_error_frame(const Frame& frame, BusErrorState& state);

/// Frame builders.
Frame make_frame(canid_t id, std::span<const std::uint8_t> data);

}  // namespace seactl::hal::can
