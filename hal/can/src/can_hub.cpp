#include "seactl/hal/can/can_hub.h"

#include <linux/can.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <vector>

namespace seactl::hal::can {

CanHub::CanHub(std::filesystem::path path) : path_(std::move(path)) {
  const std::string p = path_.string();
  sockaddr_un addr{};
  if (p.empty() || p.size() >= sizeof(addr.sun_path)) {
    throw std::runtime_error("canhub: " + p + ": expected a socket path of 1 to " +
                             std::to_string(sizeof(addr.sun_path) - 1) + " characters");
  }
  struct stat st {};
  if (::lstat(p.c_str(), &st) == 0) {
    if (!S_ISSOCK(st.st_mode)) {
      throw std::runtime_error("canhub: " + p + ": exists and is not a socket (not replaced)");
    }
    ::unlink(p.c_str());
  }
  listen_fd_ = ::socket(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (listen_fd_ < 0) throw std::runtime_error("canhub: socket: " + std::string(strerror(errno)));
  addr.sun_family = AF_UNIX;
  std::memcpy(addr.sun_path, p.c_str(), p.size());
  if (::bind(listen_fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)) != 0 ||
      ::listen(listen_fd_, 16) != 0) {
    const int e = errno;
    ::close(listen_fd_);
    throw std::runtime_error("canhub: " + p + ": " + strerror(e));
  }
}

CanHub::~CanHub() {
  for (const int fd : clients_) ::close(fd);
  ::close(listen_fd_);
  ::unlink(path_.c_str());
}

void CanHub::run(const std::atomic<bool>& stop) {
  std::vector<pollfd> fds{{listen_fd_, POLLIN, 0}};
  for (const int fd : clients_) fds.push_back({fd, POLLIN, 0});
  // The clients stay connected between run() calls; the destructor closes them.
  struct Keep {
    std::vector<pollfd>& fds;
    std::vector<int>& clients;
    ~Keep() {
      clients.clear();
      for (std::size_t i = 1; i < fds.size(); ++i) clients.push_back(fds[i].fd);
    }
  } keep{fds, clients_};
  while (!stop.load(std::memory_order_relaxed)) {
    const int r = ::poll(fds.data(), fds.size(), 50);
    if (r < 0 && errno != EINTR)
      throw std::runtime_error("canhub: poll: " + std::string(strerror(errno)));
    if (r <= 0) continue;
    std::vector<std::size_t> closed;
    for (std::size_t i = 1; i < fds.size(); ++i) {
      if ((fds[i].revents & (POLLIN | POLLHUP | POLLERR)) == 0) continue;
      // Drain this client: every packet is one frame, relayed in the order it was written.
      for (;;) {
        can_frame f;
        const ssize_t n = ::recv(fds[i].fd, &f, sizeof(f), MSG_DONTWAIT);
        if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) break;
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) {
          closed.push_back(i);
          break;
        }
        if (static_cast<std::size_t>(n) != sizeof(f)) {
          ++stats_.malformed;
          continue;
        }
        ++stats_.frames;
        for (std::size_t j = 1; j < fds.size(); ++j) {
          if (j == i) continue;
          if (::send(fds[j].fd, &f, sizeof(f), MSG_DONTWAIT | MSG_NOSIGNAL) ==
              static_cast<ssize_t>(sizeof(f))) {
            ++stats_.deliveries;
          } else {
            ++stats_.dropped;
          }
        }
      }
    }
    for (auto it = closed.rbegin(); it != closed.rend(); ++it) {
      ::close(fds[*it].fd);
      fds.erase(fds.begin() + static_cast<std::ptrdiff_t>(*it));
    }
    if (fds[0].revents & POLLIN) {
      for (;;) {
        const int c = ::accept4(listen_fd_, nullptr, nullptr, SOCK_CLOEXEC | SOCK_NONBLOCK);
        if (c < 0) break;
        // A deep enough receive queue for a few ms of a busy bus per client.
        const int size = 1 << 20;
        ::setsockopt(c, SOL_SOCKET, SO_SNDBUF, &size, sizeof(size));
        fds.push_back({c, POLLIN, 0});
        ++stats_.clients;
      }
    }
  }
}

}  // namespace seactl::hal::can
