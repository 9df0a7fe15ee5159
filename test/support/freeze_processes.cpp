// freeze_processes US EVERY_MS PID...: freezes the processes together (SIGSTOP, then SIGCONT
// after US microseconds, 0.5-1.5 times that, a fixed pseudo-random sequence) every EVERY_MS
// milliseconds, until the first of them is gone; then prints how many freezes it made. What a
// virtual machine does to its guest when the host holds it up (the "stalls for milliseconds
// now and then" of this CI machine), on purpose and often.
#include <signal.h>
#include <sys/types.h>
#include <time.h>

#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

namespace {

bool positive(const char* s, long& out) {
  char* end = nullptr;
  out = std::strtol(s, &end, 10);
  return end != s && *end == '\0' && out > 0;
}

void sleep_us(long us) {
  timespec t{us / 1'000'000, (us % 1'000'000) * 1000};
  while (nanosleep(&t, &t) != 0) {
  }
}

}  // namespace

int main(int argc, char** argv) {
  long us = 0, every_ms = 0;
  if (argc < 4 || !positive(argv[1], us) || !positive(argv[2], every_ms)) {
    std::fprintf(stderr, "usage: freeze_processes US EVERY_MS PID... (US, EVERY_MS > 0)\n");
    return 2;
  }
  std::vector<pid_t> pids;
  for (int i = 3; i < argc; ++i) {
    long p = 0;
    if (!positive(argv[i], p)) {
      std::fprintf(stderr, "freeze_processes: PID '%s' is not a positive integer\n", argv[i]);
      return 2;
    }
    pids.push_back(static_cast<pid_t>(p));
  }
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> scale(0.5, 1.5);
  long freezes = 0;
  while (kill(pids.front(), 0) == 0) {
    for (pid_t p : pids) kill(p, SIGSTOP);
    sleep_us(static_cast<long>(static_cast<double>(us) * scale(rng)));
    for (auto it = pids.rbegin(); it != pids.rend(); ++it) kill(*it, SIGCONT);
    ++freezes;
    sleep_us(every_ms * 1000);
  }
  std::printf("%ld freezes\n", freezes);
  return 0;
}
