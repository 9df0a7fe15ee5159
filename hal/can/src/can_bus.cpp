#include "seactl/hal/can/can_bus.h"

#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <ctime>

namespace seactl::hal::can {

bool passes_filters(std::span<const can_filter> filters, canid_t id) {
  if (filters.empty()) return true;
  for (const can_filter& f : filters) {
    const bool match = ((id ^ f.can_id) & f.can_mask & ~static_cast<canid_t>(CAN_INV_FILTER)) == 0;
    if ((f.can_id & CAN_INV_FILTER) ? !match : match) return true;
  }
  return false;
}

void apply_error_frame(const Frame& frame, BusErrorState& state) {
  if ((frame.can_id & CAN_ERR_FLAG) == 0) return;
  ++state.error_frames;
  const canid_t cls = frame.can_id & CAN_ERR_MASK;
  state.last_error_class = cls;
  if (cls & CAN_ERR_BUSOFF) state.bus_off = true;
  if (cls & CAN_ERR_RESTARTED) {
    state.bus_off = false;
    state.error_passive = false;
    state.error_warning = false;
  }
  if ((cls & CAN_ERR_CRTL) && frame.len >= 2) {
    const std::uint8_t c = frame.data[1];
    if (c & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) state.error_passive = true;
    if (c & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) state.error_warning = true;
    if (c == CAN_ERR_CRTL_ACTIVE) {
      state.error_passive = false;
      state.error_warning = false;
    }
  }
}

Frame make_frame(canid_t id, std::span<const std::uint8_t> data) {
  Frame f{};
  f.can_id = id;
  f.len = static_cast<std::uint8_t>(std::min<std::size_t>(data.size(), CAN_MAX_DLEN));
  std::copy_n(data.begin(), f.len, f.data);
  return f;
}

namespace {

/// One socket, either kind: the frame is read with recvmsg() and its SO_TIMESTAMPNS.
class SocketBus final : public CanBus {
 public:
  SocketBus(int fd, std::string name, BusOptions options, bool user_filters)
      : fd_(fd),
        name_(std::move(name)),
        options_(std::move(options)),
        user_filters_(user_filters) {}
  ~SocketBus() override { ::close(fd_); }

  BusStatus read(Received& out, int timeout_ms) override {
    for (;;) {
      if (timeout_ms != 0) {
        pollfd p{fd_, POLLIN, 0};
        const int r = ::poll(&p, 1, timeout_ms);
        if (r == 0) return BusStatus::kTimeout;
        if (r < 0) {
          if (errno == EINTR) continue;
          errors_.last_errno = errno;
          return BusStatus::kError;
        }
      }
      iovec iov{&out.frame, sizeof(Frame)};
      alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timespec))];
      msghdr msg{};
      msg.msg_iov = &iov;
      msg.msg_iovlen = 1;
      msg.msg_control = control;
      msg.msg_controllen = sizeof(control);
      const ssize_t n = ::recvmsg(fd_, &msg, MSG_DONTWAIT);
      if (n < 0) {
        if (errno == EAGAIN || errno == EWOULDBLOCK) {
          if (timeout_ms == 0) return BusStatus::kTimeout;
          continue;  // spurious wake-up; poll again (a timeout < 0 waits on)
        }
        if (errno == EINTR) continue;
        errors_.last_errno = errno;
        return errno == ECONNRESET ? BusStatus::kClosed : BusStatus::kError;
      }
      if (n == 0) return BusStatus::kClosed;
      if (static_cast<std::size_t>(n) != sizeof(Frame)) continue;  // not a classic CAN frame
      out.timestamp_ns = 0;
      for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c; c = CMSG_NXTHDR(&msg, c)) {
        if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SCM_TIMESTAMPNS) {
          timespec ts;
          std::memcpy(&ts, CMSG_DATA(c), sizeof(ts));
          out.timestamp_ns = static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
        }
      }
      if (out.frame.can_id & CAN_ERR_FLAG) {
        if (user_filters_ && (out.frame.can_id & CAN_ERR_MASK & options_.error_mask) == 0) {
          continue;  // SocketCAN delivers only the error classes asked for
        }
        apply_error_frame(out.frame, errors_);
        return BusStatus::kOk;
      }
      if (user_filters_ && !passes_filters(options_.filters, out.frame.can_id)) continue;
      return BusStatus::kOk;
    }
  }

  BusStatus write(const Frame& frame) override {
    for (;;) {
      const ssize_t n = ::send(fd_, &frame, sizeof(Frame), MSG_DONTWAIT | MSG_NOSIGNAL);
      if (n == static_cast<ssize_t>(sizeof(Frame))) return BusStatus::kOk;
      if (n < 0 && errno == EINTR) continue;
      if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == ENOBUFS)) {
        ++errors_.tx_dropped;
        return BusStatus::kWouldBlock;
      }
      errors_.last_errno = n < 0 ? errno : EIO;
      if (n < 0 && (errno == EPIPE || errno == ECONNRESET || errno == ENOTCONN)) {
        return BusStatus::kClosed;
      }
      return BusStatus::kError;
    }
  }

  int poll_fd() const override { return fd_; }
  const BusErrorState& error_state() const override { return errors_; }
  const std::string& name() const override { return name_; }

 private:
  int fd_;
  std::string name_;
  BusOptions options_;
  bool user_filters_;
  BusErrorState errors_;
};

[[noreturn]] void fail(const std::string& spec, const std::string& what) {
  throw BusError(spec + ": " + what);
}

std::string errno_text(int e) { return std::strerror(e); }

void enable_timestamps(int fd, const std::string& spec) {
  const int on = 1;
  if (::setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof(on)) != 0) {
    const int e = errno;
    ::close(fd);
    fail(spec, "SO_TIMESTAMPNS: " + errno_text(e));
  }
}

std::unique_ptr<CanBus> open_unix(const std::string& spec, const std::string& path,
                                  const BusOptions& options) {
  sockaddr_un addr{};
  if (path.empty() || path.size() >= sizeof(addr.sun_path)) {
    fail(spec, "expected a socket path of 1 to " + std::to_string(sizeof(addr.sun_path) - 1) +
                   " characters");
  }
  const int fd = ::socket(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0);
  if (fd < 0) fail(spec, "socket(AF_UNIX, SOCK_SEQPACKET): " + errno_text(errno));
  addr.sun_family = AF_UNIX;
  std::memcpy(addr.sun_path, path.c_str(), path.size());
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)) != 0) {
    const int e = errno;
    ::close(fd);
    fail(spec, "cannot connect to the hub (" + errno_text(e) + "; is `seactl canhub " + path +
                   "` running?)");
  }
  enable_timestamps(fd, spec);
  return std::make_unique<SocketBus>(fd, spec, options, true);
}

std::unique_ptr<CanBus> open_socketcan(const std::string& spec, const std::string& iface,
                                       const BusOptions& options) {
  if (iface.empty() || iface.size() >= IFNAMSIZ) {
    fail(spec,
         "expected an interface name of 1 to " + std::to_string(IFNAMSIZ - 1) + " characters");
  }
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) {
    fail(spec, "socket(PF_CAN, SOCK_RAW, CAN_RAW): " + errno_text(errno) +
                   " (no SocketCAN in this kernel? modprobe can-raw)");
  }
  const unsigned index = ::if_nametoindex(iface.c_str());
  if (index == 0) {
    ::close(fd);
    fail(spec, "no such interface (ip link add dev " + iface + " type vcan, or plug the adapter)");
  }
  if (!options.filters.empty()) {
    if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, options.filters.data(),
                     static_cast<socklen_t>(options.filters.size() * sizeof(can_filter))) != 0) {
      const int e = errno;
      ::close(fd);
      fail(spec, "CAN_RAW_FILTER: " + errno_text(e));
    }
  }
  if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &options.error_mask,
                   sizeof(options.error_mask)) != 0) {
    const int e = errno;
    ::close(fd);
    fail(spec, "CAN_RAW_ERR_FILTER: " + errno_text(e));
  }
  enable_timestamps(fd, spec);
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(index);
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)) != 0) {
    const int e = errno;
    ::close(fd);
    fail(spec, "bind: " + errno_text(e));
  }
  return std::make_unique<SocketBus>(fd, spec, options, false);
}

}  // namespace

bool valid_bus_spec(std::string_view spec) {
  return (spec.starts_with("unix:") && spec.size() > 5) ||
         (spec.starts_with("socketcan:") && spec.size() > 10 && spec.size() < 10 + IFNAMSIZ);
}

std::unique_ptr<CanBus> open_bus(std::string_view spec_view, const BusOptions& options) {
  const std::string spec(spec_view);
  if (spec.starts_with("unix:")) return open_unix(spec, spec.substr(5), options);
  if (spec.starts_with("socketcan:")) return open_socketcan(spec, spec.substr(10), options);
  fail(spec, "expected 'unix:PATH' or 'socketcan:IFACE'");
}

std::unique_ptr<CanBus> open_bus(std::string_view spec) { return open_bus(spec, BusOptions{}); }

}  // namespace seactl::hal::can
