#include <fcntl.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>

#include "seactl/loop/fixed_rate_executor.h"

namespace seactl::loop {
namespace {

// Touch the stack so its pages are resident before the loop runs (with mlockall they stay).
void prefault_stack(std::size_t bytes) {
  auto* block = static_cast<unsigned char*>(__builtin_alloca(bytes));
  std::memset(block, 0, bytes);
  asm volatile("" : : "r"(block) : "memory");  // keep the writes
}

}  // namespace

RealtimeReport enter_realtime(const RealtimeRequest& req) {
  RealtimeReport r;
  if (req.lock_memory) {
    if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
      r.memory_locked = true;
    } else {
      r.problems += std::string("mlockall: ") + std::strerror(errno) + "\n";
    }
  }
  prefault_stack(req.prefault_stack_bytes);
  // The default 50 us timer slack of SCHED_OTHER threads would delay every wake-up.
  prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL);
  // Hold /dev/cpu_dma_latency at 0 us for the life of the process (as cyclictest does): deep
  // C-states take tens to hundreds of microseconds to leave, every cycle.
  if (req.no_deep_idle) {
    static int pm_qos_fd = -1;
    if (pm_qos_fd < 0) pm_qos_fd = open("/dev/cpu_dma_latency", O_WRONLY | O_CLOEXEC);
    const std::int32_t zero = 0;
    if (pm_qos_fd >= 0 && write(pm_qos_fd, &zero, sizeof zero) == sizeof zero) {
      r.no_deep_idle = true;
    } else {
      r.problems += std::string("/dev/cpu_dma_latency: ") + std::strerror(errno) + "\n";
    }
  }
  if (req.priority > 0) {
    sched_param sp{};
    sp.sched_priority = req.priority;
    const int e = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
    if (e == 0) {
      r.fifo = true;
    } else {
      r.problems += std::string("SCHED_FIFO priority ") + std::to_string(req.priority) + ": " +
                    std::strerror(e) + " (needs CAP_SYS_NICE or an rtprio limit)\n";
    }
  }
  if (req.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(req.cpu, &set);
    const int e = pthread_setaffinity_np(pthread_self(), sizeof set, &set);
    if (e == 0) {
      r.affinity = true;
    } else {
      r.problems += "CPU affinity " + std::to_string(req.cpu) + ": " + std::strerror(e) + "\n";
    }
  }
  return r;
}

}  // namespace seactl::loop
