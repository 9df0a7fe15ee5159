// seactl_telemetry_udpm_publisher: pushes CycleSamples (and optionally statuses and events)
// through TelemetryChannels -> TelemetryThread -> LcmTelemetryPublisher, as the real-time loop
// will, paced on a fixed grid with sleep_until (default 1 kHz). Any LCM URL works: the UDP
// multicast test runs it inside a private network namespace, the Python decoding test writes a
// file:// log with it.
//
//   --url URL          LCM URL (default udpm://239.255.76.67:7667?ttl=0)
//   --prefix P         channel prefix (default SEACTL_)
//   --count N          cycles 0..N-1 (default 10000)
//   --period-us P      grid period (default 1000; 0: as fast as possible, retrying on a full ring)
//   --skip C           do not push cycle C's sample (repeatable; to test gap detection)
//   --status-every K   push a StatusSample on every K-th cycle (default 0: none)
//   --event-every K    push an EventSample on every K-th cycle (default 0: none)
//
// Prints one JSON line; exit status 0 only if nothing was dropped, failed or left unpublished.
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <memory>
#include <set>
#include <string>
#include <thread>

#include "seactl/telemetry/lcm_telemetry_publisher.h"
#include "seactl/telemetry/telemetry_channels.h"
#include "seactl/telemetry/telemetry_thread.h"

namespace {

using namespace seactl::telemetry;

struct Options {
  std::string url = "udpm://239.255.76.67:7667?ttl=0";
  std::string prefix = "SEACTL_";
  std::uint64_t count = 10000;
  std::uint64_t period_us = 1000;
  std::set<std::uint64_t> skip;
  std::uint64_t status_every = 0;
  std::uint64_t event_every = 0;
};

[[noreturn]] void usage(const char* why) {
  std::fprintf(stderr,
               "seactl_telemetry_udpm_publisher: %s\n"
               "usage: seactl_telemetry_udpm_publisher [--url URL] [--prefix P] [--count N] "
               "[--period-us P] [--skip C]... [--status-every K] [--event-every K]\n",
               why);
  std::exit(2);
}

std::uint64_t number(const char* s) {
  char* end = nullptr;
  const unsigned long long v = std::strtoull(s, &end, 10);
  if (end == s || *end != '\0') usage("not a non-negative integer");
  return v;
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> const char* {
      if (i + 1 >= argc) usage("option needs a value");
      return argv[++i];
    };
    if (a == "--url")
      o.url = value();
    else if (a == "--prefix")
      o.prefix = value();
    else if (a == "--count")
      o.count = number(value());
    else if (a == "--period-us")
      o.period_us = number(value());
    else if (a == "--skip")
      o.skip.insert(number(value()));
    else if (a == "--status-every")
      o.status_every = number(value());
    else if (a == "--event-every")
      o.event_every = number(value());
    else
      usage(("unknown argument " + a).c_str());
  }
  return o;
}

// On the real-time grid a full ring is a drop (counted), as in the controller; as fast as
// possible (period 0) a full ring is waited on, bypassing the drop counter.
template <typename Ring, typename T>
void wait_push(Ring& ring, const T& v) {
  while (!ring.push(v)) std::this_thread::sleep_for(std::chrono::microseconds(100));
}
void push(TelemetryChannels& ch, const CycleSample& v, bool wait) {
  if (wait)
    wait_push(ch.samples, v);
  else
    ch.push(v);
}
void push(TelemetryChannels& ch, const StatusSample& v, bool wait) {
  if (wait)
    wait_push(ch.statuses, v);
  else
    ch.push(v);
}
void push(TelemetryChannels& ch, const EventSample& v, bool wait) {
  if (wait)
    wait_push(ch.events, v);
  else
    ch.push(v);
}

}  // namespace

int main(int argc, char** argv) try {
  const Options o = parse(argc, argv);
  auto channels = std::make_unique<TelemetryChannels>();
  LcmTelemetryPublisher publisher(o.url, o.prefix);
  TelemetryThread thread(*channels, publisher);
  thread.start();

  const bool wait = o.period_us == 0;

  std::uint64_t samples = 0, statuses = 0, events = 0, late = 0;
  const auto period = std::chrono::microseconds(o.period_us);
  const auto t0 = std::chrono::steady_clock::now();
  for (std::uint64_t k = 0; k < o.count; ++k) {
    const auto deadline = t0 + k * period;
    if (o.period_us != 0) {
      std::this_thread::sleep_until(deadline);
      if (std::chrono::steady_clock::now() - deadline > period) ++late;
    }
    const std::int64_t time_ns =
        std::chrono::duration_cast<std::chrono::nanoseconds>(deadline.time_since_epoch()).count();
    if (!o.skip.contains(k)) {
      CycleSample s;
      s.time_ns = time_ns;
      s.cycle = k;
      s.mode = static_cast<std::uint8_t>(1 + (k / 1000) % 3);
      s.supervisor_state = static_cast<std::uint8_t>(SupervisorState::kRunning);
      s.force_reference = 0.001 * static_cast<double>(k);
      s.command = -0.5 * static_cast<double>(k);
      push(*channels, s, wait);
      ++samples;
    }
    if (o.status_every != 0 && k % o.status_every == 0) {
      StatusSample st;
      st.time_ns = time_ns;
      st.cycles = k;
      st.sample_drops = channels->sample_drops();
      st.event_drops = channels->event_drops();
      st.supervisor_state = static_cast<std::uint8_t>(SupervisorState::kRunning);
      std::snprintf(st.config_hash.data(), st.config_hash.size(), "%s", "0123456789abcdef");
      push(*channels, st, wait);
      ++statuses;
    }
    if (o.event_every != 0 && k % o.event_every == 0) {
      EventSample e;
      e.time_ns = time_ns;
      e.cycle = k;
      e.kind = static_cast<std::uint8_t>(EventKind::kInfo);
      e.code = static_cast<std::int32_t>(k);
      std::snprintf(e.text.data(), e.text.size(), "event at cycle %llu",
                    static_cast<unsigned long long>(k));
      push(*channels, e, wait);
      ++events;
    }
  }
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  thread.stop();

  const std::uint64_t drops =
      channels->sample_drops() + channels->status_drops() + channels->event_drops();
  const bool ok = drops == 0 && publisher.failures() == 0 && thread.publish_errors() == 0 &&
                  thread.samples_published() == samples &&
                  thread.statuses_published() == statuses && thread.events_published() == events;
  std::printf(
      "{\"url\":\"%s\",\"samples\":%llu,\"statuses\":%llu,\"events\":%llu,\"published\":%llu,"
      "\"drops\":%llu,\"lcm_failures\":%llu,\"publish_errors\":%llu,\"late_cycles\":%llu,"
      "\"elapsed_s\":%.3f,\"ok\":%s}\n",
      o.url.c_str(), static_cast<unsigned long long>(samples),
      static_cast<unsigned long long>(statuses), static_cast<unsigned long long>(events),
      static_cast<unsigned long long>(thread.published()), static_cast<unsigned long long>(drops),
      static_cast<unsigned long long>(publisher.failures()),
      static_cast<unsigned long long>(thread.publish_errors()),
      static_cast<unsigned long long>(late), elapsed, ok ? "true" : "false");
  return ok ? 0 : 1;
} catch (const std::exception& e) {
  std::fprintf(stderr, "seactl_telemetry_udpm_publisher: %s\n", e.what());
  return 1;
}
