// seactl: the SEA controller program. Wiring only: configuration, backend, report.
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>
#include <string_view>
#include <vector>

#include "json_writer.h"
#include "seactl/config/run_config.h"
#include "sim_run.h"

namespace {

constexpr int kExitOk = 0;
constexpr int kExitBadInput = 2;
constexpr int kExitFault = 3;

constexpr const char* kUsage = R"(seactl: real-time controller for series-elastic-actuator robots

usage: seactl <command> --config FILE [--json]

commands:
  run            run the rig of FILE on its backend (sim: as fast as the CPU allows)
                 and print a summary
  check-config   load and validate FILE and everything it names, then exit
  help           show this text

options:
  --config FILE  a run file, e.g. config/srpar/run_default.yaml
  --json         machine-readable result on stdout

exit codes: 0 ok, 2 bad input (usage or configuration), 3 fault during the run
)";

struct Args {
  std::string command;
  std::string config;
  bool json = false;
};

int usage_error(const std::string& msg) {
  std::fprintf(stderr, "seactl: %s\n\n%s", msg.c_str(), kUsage);
  return kExitBadInput;
}

int report_config_error(const seactl::config::ConfigError& e, bool json) {
  if (json) {
    seactl::apps::JsonWriter j;
    j.begin().key("ok").value(false).key("error").value("config");
    j.key("file").value(e.file()).key("key").value(e.key_path());
    j.key("message").value(std::string_view(e.what())).end();
    std::printf("%s\n", j.str().c_str());
  }
  std::fprintf(stderr, "seactl: configuration error: %s\n", e.what());
  return kExitBadInput;
}

}  // namespace

int main(int argc, char** argv) {
  Args args;
  std::vector<std::string_view> rest(argv + 1, argv + argc);
  for (std::size_t i = 0; i < rest.size(); ++i) {
    const std::string_view a = rest[i];
    if (a == "--help" || a == "-h" || a == "help") {
      std::fputs(kUsage, stdout);
      return kExitOk;
    } else if (a == "--json") {
      args.json = true;
    } else if (a == "--config") {
      if (i + 1 >= rest.size()) return usage_error("--config needs a file");
      args.config = std::string(rest[++i]);
    } else if (a.starts_with("--config=")) {
      args.config = std::string(a.substr(9));
    } else if (a.starts_with("-")) {
      return usage_error("unknown option '" + std::string(a) + "'");
    } else if (args.command.empty()) {
      args.command = std::string(a);
    } else {
      return usage_error("unexpected argument '" + std::string(a) + "'");
    }
  }
  if (args.command.empty()) return usage_error("no command given");
  if (args.command != "run" && args.command != "check-config") {
    return usage_error("unknown command '" + args.command + "'");
  }
  if (args.config.empty()) return usage_error("'" + args.command + "' needs --config FILE");

  seactl::config::RunConfig rc;
  try {
    rc = seactl::config::load_run_config(args.config);
  } catch (const seactl::config::ConfigError& e) {
    return report_config_error(e, args.json);
  }

  if (args.command == "check-config") {
    if (args.json) {
      seactl::apps::JsonWriter j;
      j.begin().key("ok").value(true).key("config").value(args.config).end();
      std::printf("%s\n", j.str().c_str());
    } else {
      std::printf("%s: ok (%s rig, %s backend, %.0f Hz)\n", args.config.c_str(),
                  rc.srpar ? "srpar" : "fourbythree_joint", rc.backend.c_str(), rc.loop.rate_hz);
    }
    return kExitOk;
  }

  seactl::apps::RunSummary summary;
  bool ok = false;
  try {
    ok = seactl::apps::run_simulation(rc, summary);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "seactl: run failed: %s\n", e.what());
    return kExitFault;
  }
  if (args.json) {
    std::printf("%s\n", seactl::apps::summary_json(summary).c_str());
  } else {
    std::fputs(seactl::apps::summary_text(summary).c_str(), stdout);
  }
  return ok ? kExitOk : kExitFault;
}
