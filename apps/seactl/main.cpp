// seactl: the SEA controller program. Wiring only: configuration, backend, report.
#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>
#include <string_view>
#include <vector>

#include "commands.h"
#include "json_writer.h"
#include "output_file.h"
#include "seactl/config/config_error.h"

namespace seactl::apps {
namespace {

constexpr const char* kUsage = R"(seactl: real-time controller for series-elastic-actuator robots

usage:
  seactl run --config RUN.yaml [--json]
      run the rig of RUN.yaml on its backend and clock, print a summary; SIGINT, SIGTERM,
      SIGHUP, SIGQUIT, SIGUSR1/2 and SIGALRM end the run in a safe stop
  seactl check-config --config RUN.yaml [--print] [--json]
      load and validate RUN.yaml and every file it names, then exit; --print lists every value
      the run uses (after defaults) with its unit and the file it comes from
  seactl design rrdmjls --config DESIGN.yaml [--identified ID.yaml] [--patient PATIENT.yaml]
                        [--out GAINS.yaml] [--json] [--force] [--sweep]
      RR-DMJLS gain tables by the backward recursion of Eq. 43; refuses to write a table whose
      closed loop is not mean-square stable unless --force; --identified takes K_s, the delay,
      the ranges of K_s and the drive's gain and the force noise from `seactl identify`'s file
      (the run then names it as its identification:); --patient designs for that patient
      file (`seactl identify patient`'s) in place of the design file's (the run names it as
      its patient:)
  seactl design hinf --c2d --config CONTINUOUS.yaml [--out FILTER.yaml] [--sample-time 0.001]
      exact ZOH discretization (double precision) of a continuous H-infinity controller, as
      tools/hinf/hinf_synthesis.py writes it, into the discrete filter the runtime loads
  seactl design tune [--config RUN.yaml] [--payload PAYLOAD.yaml | --identified ID.yaml]
                     [--box 5] [--json] [--out REPORT.json]
      the rotary joint's cascade gains by the tuning rules (Eqs. 17-18), crossovers, phase
      margin and Ms of both loops, continuous and at 1 kHz with one sample of delay, and Ms
      over the rules' box; --out writes that report (the --json document) to a file;
      --identified takes J_l and h from the rotary joint's `seactl identify` file
  seactl experiment force-steps --controller rrdmjls|hinf
                               --mode fixed|resistive|passive|resistive-passive
                               [--transition 0.05] [--json]
  seactl experiment markov-switch --controller rrdmjls|hinf [--json]
  seactl experiment random-switching --controller rrdmjls|hinf [--period 1.0] [--seed 1] [--json]
  seactl experiment impedance --controller rrdmjls|hinf [--bv 0|5] [--json]
  seactl experiment force-chirp [--controller rrdmjls|hinf] [--mode M] [--f-end 8]
                               [--amplitude 100] [--sweep-time S] [--points 200] [--json]
  seactl experiment impedance-chirp [--controller rrdmjls|hinf] [--mode M] [--f-end 8]
                                   [--amplitude 0.2] [--bv 0] [--sweep-time S] [--points 200]
                                   [--json]
      the paper's closed-loop experiments on the simulated plant, with their metrics (e_qc of
      Eq. 55, rise times, K_r and B_r of Eqs. 56-58; the chirps' F_s/F_d or J F_s/phi_e
      frequency response per mode, peak, -3 dB bandwidth and phase there, Figs. 9 and 12);
      --config overrides the base run file (and names the controller); --log writes the LCM
      log (build/experiment_NAME.lcmlog) even if the run file does not
  seactl experiment nyquist [--velocity-crossover 10] [--box 3] [--points 400] [--json]
                            [--out CURVES.json]
      rotary joint: the Nyquist curves of the inner and outer loops the tuning rules give over
      their box and for the run file's joint, with Ms (Figs. 6 and 7 of Ghidini et al.); --out
      writes the curves (the --json document) to a file
  seactl experiment detection [--detector impedance|paper] [--period 0.5] [--seeds 20] [--seed 1]
                              [--initial fixed] [--duration 30] [--voluntary patient|none]
                              [--config RUN.yaml] [--json]
      the mode detector against the simulated patient: the run file as it is, then SEEDS runs
      of Markov switching (Eq. 36 every PERIOD s): agreement, detection delay, forbidden jumps,
      the stiffness estimate 1 s after each switch and the tau_h observer's error
  seactl experiment trapezoid [--payload PAYLOAD.yaml] [--frozen] [--config RUN.yaml] [--json]
      rotary joint, Sec. 4 of Ghidini et al.: the 0 -> 1.5708 -> 0 rad trapezoid with each disk
      of Table 11 (or the one given), gains scheduled or frozen at the no-payload value
  seactl identify --config RUN.yaml [--out ID.yaml] [--rms 5] [--f-max 200] [--periods 5]
                  [--json]
      SRPAR: the rig's drive and the load its motor sees, from its own data: an open-loop
      multisine on the motor velocity (the platform locked), the supervisor on, refused if a
      limit bound (current above half its limit, I2t above 0.3); the drive's gain, bandwidth
      and delay, K_s, the motor's inertia and damping, with 95 % intervals, and the sensors'
      noise; --out writes them (and the lines beside the model) for `design rrdmjls`.
      Rotary joint: the run file's trapezoid in closed loop (refused if |tau| passed half the
      joint's max_torque or I2t 0.3), J_l with the payload, the spring's damping h and the
      backlash from the two encoders, and from the drive's torque the motor's J_m, viscous f_m
      and Coulomb C_m, with 95 % intervals
  seactl identify patient --config RUN.yaml [--out PATIENT.yaml] [--name NAME] [--rms 5]
                          [--periods 4] [--json]
      SRPAR: the ankle of the patient on the platform, per mode (resistive: the patient holds
      the platform; passive: lets it lead): a multisine on the force reference under the run's
      force law, 0.25-30 Hz, the supervisor on, refused if a limit bound; J_h, C_h and K_h with
      95 % intervals from J F_s / phi_l; --out writes the patient's file (named NAME, else the
      run's patient's), the rest of it the run's patient file's
  seactl identify payload --config RUN.yaml --mass KG [--name NAME] [--out PAYLOAD.yaml] [--json]
      Rotary joint: the payload mounted, as its payload file: the run file's trapezoid as for
      identify, axis_inertia = the measured J_l less the URDF link's, the mass as weighed
      (--mass; inertia does not give it); refused if a limit bound, if the link measures less
      than the URDF's link alone, or if the tuning rules refuse the J_l. Name the file in the
      task's prescription (payload:) for the run to carry it
  seactl verify --config RUN.yaml [--out VERIFY.yaml] [--rms 2] [--preload N_M] [--json]
      SRPAR, the rig design's RR-DMJLS law: the force loop F_s / F_d measured in closed loop
      (a multisine on the force reference, 1-60 Hz, the user held in each mode in turn, the
      supervisor on, refused if a limit bound) against what its design predicts at each line;
      PASS, or what differs (exit 2): a design that verify fails is not to be used on that rig;
      --out writes every line beside its prediction (tools/identify/plot_verification.py).
      Rotary joint: the cascade's tracking q / q_d (a position multisine, 0.25-20 Hz, each line
      the same speed, 8 periods, --rms in rad, 0.015 unless given; refused if |tau| passed half
      of max_torque) against the same
      run on the joint as its files describe it, simulated (the payload, the backlash and the
      friction), and the tuning rules' linear loop beside it; --preload: the constant torque
      [N m] that a weight hung on the link applies (the prediction carries it), which keeps the
      spring on one side of the backlash's gap; verify says whether the gap was crossed
  seactl canhub PATH
      a CAN bus on an AF_UNIX SOCK_SEQPACKET socket at PATH: relays every struct can_frame to
      every other client, as a bus does (the unix: transport of backend: epos), until SIGINT/TERM
  seactl virtual-epos --bus unix:PATH|socketcan:IFACE [--node-id 1] [--config RUN.yaml]
                      [--fault LIST] [--duration S] [--json]
      a simulated EPOS4 speaking CANopen (SDO, PDO, SYNC, NMT, heartbeat, EMCY, CiA 402) over
      the plant of RUN.yaml (the SRPAR's in CSV, the rotary joint's in CST); faults: drop-tpdo@SYNC[:N], late-tpdo@SYNC:US,
      emcy@SYNC:CODE, heartbeat-loss@SYNC, bus-off@SYNC, power-cycle@SYNC, quick-stop@SYNC,
      sdo-abort:INDEX, encoder-offset:RAD (the counter boots RAD of ankle off), homing-error,
      estop-press@SYNC (the emergency-stop input reads pressed from then on)
  seactl help

options:
  --config FILE  input file, e.g. config/srpar/run_default.yaml
  --out FILE     output file of a design command (design rrdmjls, design hinf, design tune,
                 experiment nyquist, identify, verify; refused elsewhere); never one of the
                 files the command reads (compared by device and inode), never an existing file
                 of another kind;
                 written to a temporary file and renamed into place, so whole or not at all
  --json         machine-readable result on stdout

exit codes: 0 ok, 2 bad input (usage, configuration, or a design that fails its checks or
            its verification),
            3 fault during a run; output that cannot be written to stdout (its reader gone)
            is said on stderr and exits 2 (a run then prints its summary on stderr and keeps
            its exit code)
)";

int usage_error(const std::string& msg) {
  std::fprintf(stderr, "seactl: %s\n\n%s", msg.c_str(), kUsage);
  return kExitBadInput;
}

}  // namespace

int report_config_error(const std::exception& e, const std::string& file, const std::string& key,
                        bool json) {
  if (json) {
    JsonWriter j;
    j.begin().key("ok").value(false).key("error").value("config");
    j.key("file").value(file).key("key").value(key);
    j.key("message").value(std::string_view(e.what())).end();
    std::printf("%s\n", j.str().c_str());
  }
  std::fprintf(stderr, "seactl: configuration error: %s\n", e.what());
  return kExitBadInput;
}

int main_impl(int argc, char** argv) {
  Args args;
  const std::vector<std::string_view> rest(argv + 1, argv + argc);
  std::vector<std::string_view> seen;  // the fixed options and flags: each at most once
  for (std::size_t i = 0; i < rest.size(); ++i) {
    const std::string_view a = rest[i];
    const auto value = [&](std::string& out) {
      if (i + 1 >= rest.size()) return false;
      out = std::string(rest[++i]);
      return true;
    };
    if (a == "--json" || a == "--force" || a == "--c2d" || a == "--frozen" || a == "--sweep" ||
        a == "--log" || a == "--print" || a == "--config" || a == "--out") {
      for (std::string_view s : seen) {
        if (s == a) return usage_error(std::string(a) + " given twice");
      }
      seen.push_back(a);
    }
    if (a == "--help" || a == "-h" || a == "help") {
      std::fputs(kUsage, stdout);
      // Where the commands' defaults come from: the installed configuration, or the sources'.
      std::printf("\nshipped configuration: %s\n", shipped_config_dir().c_str());
      return kExitOk;
    } else if (a == "--json") {
      args.json = true;
    } else if (a == "--force") {
      args.force = true;
    } else if (a == "--c2d") {
      args.c2d = true;
    } else if (a == "--frozen") {
      args.frozen = true;
    } else if (a == "--sweep") {
      args.sweep = true;
    } else if (a == "--log") {
      args.log = true;
    } else if (a == "--print") {
      args.print = true;
    } else if (a == "--config") {
      // An empty path would read as "not given" and fall back to a default file.
      if (!value(args.config) || args.config.empty()) return usage_error("--config needs a file");
    } else if (a == "--out") {
      if (!value(args.out) || args.out.empty()) return usage_error("--out needs a file");
      if (!output_path_is_writable_file(args.out)) {
        return usage_error("cannot write " + args.out + " (--out)" +
                           ": not a regular file (a FIFO, a device or a directory)");
      }
    } else if (a == "--") {
      // Not an end-of-options marker here: as an option it would silently eat the next word.
      return usage_error("unknown option '--'");
    } else if (a.starts_with("--")) {
      std::string v;
      if (!value(v)) return usage_error("option '" + std::string(a) + "' needs a value");
      args.options.emplace_back(std::string(a.substr(2)), v);
    } else {
      args.words.emplace_back(a);
    }
  }
  if (args.words.empty()) return usage_error("no command given");
  const std::string& cmd = args.words[0];
  // A flag the command does not read is refused, not ignored: `run --sweep` or `virtual-epos
  // --frozen` would otherwise look accepted.
  {
    const std::string sub = args.words.size() > 1 ? args.words[1] : "";
    // --out only where a command writes a file: the designs, the tuning report and the
    // Nyquist curves (issue 22: run, check-config, experiment nyquist and design tune took it
    // and wrote nothing).
    std::vector<std::string_view> allowed = {"--json"};
    if (cmd == "design" && sub == "rrdmjls") allowed = {"--json", "--force", "--sweep", "--out"};
    if (cmd == "design" && sub == "hinf") allowed = {"--json", "--c2d", "--out"};
    if (cmd == "design" && sub == "tune") allowed = {"--json", "--out"};
    if (cmd == "experiment") allowed = {"--json", "--log", "--frozen"};
    if (cmd == "experiment" && sub == "nyquist") allowed = {"--json", "--out"};
    if (cmd == "check-config") allowed = {"--json", "--print"};
    if (cmd == "identify") allowed = {"--json", "--out"};
    if (cmd == "verify") allowed = {"--json", "--out"};
    if (cmd == "canhub") allowed = {};
    const std::pair<bool, std::string_view> flags[] = {
        {args.json, "--json"},     {args.force, "--force"},     {args.c2d, "--c2d"},
        {args.frozen, "--frozen"}, {args.sweep, "--sweep"},     {args.log, "--log"},
        {args.print, "--print"},   {!args.out.empty(), "--out"}};
    for (const auto& [given, name] : flags) {
      if (!given) continue;
      bool ok = false;
      for (std::string_view x : allowed) ok = ok || x == name;
      if (!ok) {
        const std::string what = sub.empty() || cmd == "run" || cmd == "check-config" ||
                                         cmd == "canhub" || cmd == "virtual-epos"
                                     ? cmd
                                     : cmd + " " + sub;
        return usage_error(std::string(name) + " is not an option of '" + what + "'");
      }
    }
  }
  if (cmd == "run" || cmd == "check-config") {
    if (args.words.size() > 1) return usage_error("unexpected argument '" + args.words[1] + "'");
    return run_or_check(args);
  }
  if (cmd == "design") {
    if (args.words.size() != 2) return usage_error("'design' needs one of: rrdmjls, hinf, tune");
    if (args.words[1] == "rrdmjls") return design_rrdmjls(args);
    if (args.words[1] == "hinf") return design_hinf(args);
    if (args.words[1] == "tune") return design_tune(args);
    return usage_error("unknown design '" + args.words[1] + "'");
  }
  if (cmd == "experiment") return experiment(args);
  if (cmd == "identify") return identify(args);
  if (cmd == "verify") return verify(args);
  if (cmd == "canhub") return canhub(args);
  if (cmd == "virtual-epos") return virtual_epos(args);
  return usage_error("unknown command '" + cmd + "'");
}

}  // namespace seactl::apps

namespace {

/// A closed standard descriptor is reopened on /dev/null before anything opens a file: else
/// the first file opened (a run file, a telemetry log, a design's --out) would become fd 1 and
/// the report would be written into it. Stdout is reopened read-only, so that writing to it
/// fails (EBADF) and is reported like a closed pipe; stdin and stderr as plain /dev/null.
void reopen_closed_standard_fds() {
  for (int fd : {STDIN_FILENO, STDOUT_FILENO, STDERR_FILENO}) {
    if (::fcntl(fd, F_GETFD) != -1 || errno != EBADF) continue;
    const int flags = fd == STDERR_FILENO ? O_WRONLY : O_RDONLY;
    const int got = ::open("/dev/null", flags | O_CLOEXEC);
    if (got >= 0 && got != fd) {
      ::dup2(got, fd);  // the lowest free descriptor is fd itself; kept for safety
      ::close(got);
    } else if (got == fd) {
      ::fcntl(fd, F_SETFD, 0);  // a standard descriptor is inherited by children
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  // Before anything else: a reader of stdout that is gone (`seactl run ... | head -c 10`) must
  // give a write error to report, not a death by SIGPIPE (exit 141) in the middle of printing
  // the summary of a run. The run session saves and restores this disposition (ignored).
  std::signal(SIGPIPE, SIG_IGN);
  reopen_closed_standard_fds();
  int rc = seactl::apps::main_impl(argc, argv);
  // Whatever is still buffered goes out now, and a lost stdout (a closed pipe, a full disk) is
  // said on stderr: the command's result did not reach its reader (exit 2 if it had none).
  errno = 0;
  const bool flushed = std::fflush(stdout) == 0;
  const int err = errno;
  if (!flushed || std::ferror(stdout)) {
    std::fprintf(stderr, "seactl: cannot write to stdout (%s): its output was lost\n",
                 flushed || err == 0 ? "a write failed" : std::strerror(err));
    if (rc == seactl::apps::kExitOk) rc = seactl::apps::kExitBadInput;
  }
  return rc;
}
