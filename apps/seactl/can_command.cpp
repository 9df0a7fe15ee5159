// seactl canhub / virtual-epos: parsing and printing; the hub and the drive live in hal/.
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <thread>

#include "commands.h"
#include "json_writer.h"
#include "seactl/config/config_error.h"
#include "seactl/config/run_config.h"
#include "seactl/hal/can/can_bus.h"
#include "seactl/hal/can/can_hub.h"
#include "seactl/hal/epos/epos_device_tables.h"
#include "seactl/hal/epos/virtual_epos.h"

namespace seactl::apps {
namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_can_stop_signal(int) { g_stop.store(true); }

void install_stop_signals() {
  struct sigaction sa {};
  sa.sa_handler = on_can_stop_signal;
  sigemptyset(&sa.sa_mask);
  for (int s : {SIGINT, SIGTERM, SIGHUP}) sigaction(s, &sa, nullptr);
  std::signal(SIGPIPE, SIG_IGN);
}

std::string latency_text(const hal::epos::LatencyFigures& f) {
  char b[96];
  std::snprintf(b, sizeof(b), "p50 %.1f us, p99 %.1f us, max %.1f us (%zu)", f.p50, f.p99, f.max,
                f.count);
  return b;
}

void latency_json(JsonWriter& j, const char* key, const hal::epos::LatencyFigures& f) {
  j.key(key).object();
  j.key("count").value(static_cast<long long>(f.count));
  j.key("p50_us").value(f.p50).key("p99_us").value(f.p99).key("max_us").value(f.max);
  j.end_object();
}

}  // namespace

int canhub(const Args& args) {
  if (args.words.size() < 2) return bad_input("'canhub' needs the socket path: seactl canhub PATH");
  if (args.words.size() > 2) {
    return bad_input("unexpected argument '" + args.words[2] + "' ('canhub' takes one PATH)");
  }
  if (!expect_options(args, {})) return kExitBadInput;
  try {
    hal::can::CanHub hub(args.words[1]);
    install_stop_signals();
    std::fprintf(stderr, "seactl canhub: relaying on unix:%s (SIGINT/SIGTERM to stop)\n",
                 args.words[1].c_str());
    hub.run(g_stop);
    const hal::can::HubStats& s = hub.stats();
    std::fprintf(
        stderr,
        "seactl canhub: %llu frames, %llu deliveries, %llu dropped, %llu malformed, "
        "%llu clients\n",
        static_cast<unsigned long long>(s.frames), static_cast<unsigned long long>(s.deliveries),
        static_cast<unsigned long long>(s.dropped), static_cast<unsigned long long>(s.malformed),
        static_cast<unsigned long long>(s.clients));
    return kExitOk;
  } catch (const std::exception& e) {
    return bad_input(e.what());
  }
}

int virtual_epos(const Args& args) {
  if (args.words.size() != 1) return bad_input("unexpected argument '" + args.words[1] + "'");
  if (!expect_options(args, {"bus", "node-id", "fault", "duration"})) return kExitBadInput;
  const std::string* bus = args.option("bus");
  if (!bus) return bad_input("'virtual-epos' needs --bus unix:PATH or --bus socketcan:IFACE");
  if (!hal::can::valid_bus_spec(*bus)) {
    return bad_input("--bus: expected 'unix:PATH' or 'socketcan:IFACE', got '" + *bus + "'");
  }
  const auto node = integer_option(args, "node-id", 1, 1, 127);
  const auto duration = number_option(args, "duration", 0.0, 0.0, 1e6, "s");
  if (!node || !duration) return kExitBadInput;
  hal::epos::VirtualEposOptions o;
  o.node_id = static_cast<std::uint8_t>(*node);
  o.log = stderr;
  if (const std::string* faults = args.option("fault")) {
    std::size_t start = 0;
    while (start <= faults->size()) {
      const std::size_t comma = faults->find(',', start);
      const std::string one =
          faults->substr(start, comma == std::string::npos ? std::string::npos : comma - start);
      try {
        o.faults.push_back(hal::epos::parse_virtual_epos_fault(one));
      } catch (const std::invalid_argument& e) {
        return bad_input(std::string("--fault: ") + e.what());
      }
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
  }
  // The plant behind the drive: the run file's SRPAR platform, patient and sim section, or its
  // rotary joint, payload (and payload changes) and sim section (the CST personality). The run
  // file the master will use: a default would simulate another plant than the master's.
  if (args.config.empty()) {
    return bad_input(
        "'virtual-epos' needs --config RUN.yaml: the run file the master will use (the drive "
        "simulates its plant and has the dictionary of its epos.device)");
  }
  const std::string& file = args.config;
  config::RunConfig rc;
  try {
    rc = config::load_run_config(file);
    print_config_warnings(rc);
  } catch (const config::ConfigError& e) {
    return report_config_error(e, file, "", args.json);
  }
  try {
    // The dictionary of the drive the run file names (epos.device, epos.device_description):
    // the virtual drive aborts where that drive would.
    if (rc.backend == config::BackendKind::kEpos) {
      o.description = hal::epos::drive_description(rc.epos);
      o.emergency_stop_bit = rc.epos.emergency_stop_bit;  // the switch on its input
    }
    o.plant_hash = rc.plant_hash;
    o.plant_file = std::filesystem::path(file).filename().string();
    const std::unique_ptr<hal::can::CanBus> b = hal::can::open_bus(*bus);
    install_stop_signals();
    const std::unique_ptr<hal::epos::VirtualEpos> owned =
        rc.srpar ? std::make_unique<hal::epos::VirtualEpos>(*rc.srpar, rc.sim, *b, o)
                 : std::make_unique<hal::epos::VirtualEpos>(*rc.rotary, rc.sim, *b, o);
    hal::epos::VirtualEpos& drive = *owned;
    std::fprintf(stderr, "seactl virtual-epos: node %u on %s\n", static_cast<unsigned>(o.node_id),
                 bus->c_str());
    std::thread timer;
    if (*duration > 0.0) {
      timer = std::thread([d = *duration] {
        const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(d);
        while (!g_stop.load() && std::chrono::steady_clock::now() < end) {
          std::this_thread::sleep_for(std::chrono::milliseconds(20));
        }
        g_stop.store(true);
      });
    }
    drive.run(g_stop);
    g_stop.store(true);
    if (timer.joinable()) timer.join();
    const hal::epos::VirtualEposReport r = drive.report();
    if (args.json) {
      JsonWriter j;
      j.begin().key("ok").value(true).key("node_id").value(static_cast<long long>(o.node_id));
      j.key("syncs")
          .value(static_cast<long long>(r.syncs))
          .key("rpdos")
          .value(static_cast<long long>(r.rpdos))
          .key("missed_rpdos")
          .value(static_cast<long long>(r.missed_rpdos));
      j.key("tpdos_sent")
          .value(static_cast<long long>(r.tpdos_sent))
          .key("emcy_sent")
          .value(static_cast<long long>(r.emcy_sent));
      j.key("sdo_requests").value(static_cast<long long>(r.sdo_requests));
      latency_json(j, "sync_to_rpdo", r.sync_to_rpdo);
      latency_json(j, "rpdo_to_sync", r.rpdo_to_sync);
      latency_json(j, "sync_interval", r.sync_interval);
      j.key("heartbeat_lost")
          .value(r.heartbeat_lost)
          .key("heartbeat_silence_ms")
          .value(r.heartbeat_silence_ms);
      j.key("state").value(hal::canopen::cia402::to_string(drive.state()));
      j.end();
      std::printf("%s\n", j.str().c_str());
    } else {
      std::printf("seactl virtual-epos: node %u\n", static_cast<unsigned>(o.node_id));
      std::printf("  %-28s %llu (RPDOs %llu, SYNCs without an RPDO before them %llu)\n", "SYNCs",
                  static_cast<unsigned long long>(r.syncs),
                  static_cast<unsigned long long>(r.rpdos),
                  static_cast<unsigned long long>(r.missed_rpdos));
      std::printf("  %-28s %s\n", "SYNC -> next RPDO", latency_text(r.sync_to_rpdo).c_str());
      std::printf("  %-28s %s\n", "RPDO -> its SYNC", latency_text(r.rpdo_to_sync).c_str());
      std::printf("  %-28s %s\n", "SYNC interval", latency_text(r.sync_interval).c_str());
      std::printf("  %-28s %s\n", "state",
                  std::string(hal::canopen::cia402::to_string(drive.state())).c_str());
    }
    return kExitOk;
  } catch (const std::exception& e) {
    return bad_input(e.what());
  }
}

}  // namespace seactl::apps
