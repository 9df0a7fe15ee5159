#pragma once

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace seactl::hal::can {

/// What the hub relayed, for its report.
struct HubStats {
  std::uint64_t frames = 0;      ///< frames received from clients
  std::uint64_t deliveries = 0;  ///< frames written to other clients
  std::uint64_t dropped = 0;     ///< deliveries refused by a full client queue
  std::uint64_t malformed = 0;   ///< packets that were not one struct can_frame
  std::uint64_t clients = 0;     ///< clients that ever connected
};

/// A CAN bus made of an AF_UNIX SOCK_SEQPACKET socket: every frame a client writes goes to
/// every other client, in order, as on a bus (no echo to the sender, as SocketCAN without
/// CAN_RAW_RECV_OWN_MSGS). A full client queue drops that client's copy, counted (a bus has no
/// back-pressure). One thread, poll(); not real-time, and not in the controller's process.
class CanHub {
 public:
  /// Creates the socket at `path` (an existing socket file there is replaced). Throws
  /// std::runtime_error naming the path and the reason.
  explicit CanHub(std::filesystem::path path);
  ~CanHub();
  CanHub(const CanHub&) = delete;
  CanHub& operator=(const CanHub&) = delete;

  /// Relays until `stop` becomes true (checked every 50 ms).
  void run(const std::atomic<bool>& stop);
  const HubStats& stats() const { return stats_; }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  int listen_fd_ = -1;
  std::vector<int> clients_;
  HubStats stats_;
};

}  // namespace seactl::hal::can
