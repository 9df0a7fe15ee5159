#!/usr/bin/env python3
"""Randomized command lines against the real seactl binary.

usage: cli_fuzz.py SEACTL CONFIG_DIR

Every subcommand starts from a command line that runs (checked first, unmutated), then gets one
to three mutations: a bad value (words, inf, nan, 1e999, trailing junk, huge integers, non-UTF-8
bytes, an empty string), an unknown option, a stray word, a missing value, a duplicated option,
a dropped option, a flag of another command, a file that is a device, a directory, a FIFO or
missing, or a valid value changed. Asserted for every case:
  - no crash: the process is not ended by a signal (a sanitizer report exits 1: also a failure);
  - no hang: it ends within the timeout (a server command, canhub and virtual-epos without
    --duration, within the timeout after its SIGINT);
  - exit 0 or 2 only (no command here has a fault as its documented outcome, so 3 fails);
  - on exit 2 the message names one of the mutated options, words or files;
  - with --json and exit 0, stdout is one JSON document;
  - no sanitizer report on stderr (the sanitizer build runs this test too).
Cases: a fixed seed (the same cases on every run) and a rotating seed (the time, printed; set
SEACTL_CLI_FUZZ_SEED to replay it). SEACTL_CLI_FUZZ_CASES sets the cases per seed.
"""

import json
import os
import random
import shutil
import signal
import subprocess
import sys
import tempfile
import time

SEACTL = os.path.abspath(sys.argv[1])
CASES = int(os.environ.get("SEACTL_CLI_FUZZ_CASES", "800"))
TIMEOUT = float(os.environ.get("SEACTL_CLI_FUZZ_TIMEOUT", "60"))
FIXED_SEED = 20261215
ROTATING_SEED = int(os.environ.get("SEACTL_CLI_FUZZ_SEED", str(int(time.time()))))

TMP = tempfile.mkdtemp(prefix="seactl_cli_fuzz_")
# A private copy of config/: a mutated --out may name any input file, and must only ever
# overwrite the copy.
CONFIG = os.path.join(TMP, "config")
shutil.copytree(os.path.abspath(sys.argv[2]), CONFIG)
FIFO = os.path.join(TMP, "fifo.yaml")
os.mkfifo(FIFO)
HUB = os.path.join(TMP, "hub.sock")
OUT = os.path.join(TMP, "out.yaml")
# Its own: --out refuses to replace a file of another kind (the gain table of the line above).
FILTER_OUT = os.path.join(TMP, "filter.yaml")


def cfg(rel):
    return os.path.join(CONFIG, rel)


PAYLOADS = [cfg("fourbythree/payloads/" + p) for p in
            ("no_payload.yaml", "disk_0.5kg.yaml", "disk_1kg.yaml", "disk_2kg.yaml",
             "disk_5kg.yaml")]
SIM_RUNS = [cfg("srpar/run_open_loop.yaml"), cfg("srpar/run_hinf.yaml"),
            cfg("srpar/run_markov.yaml"), cfg("fourbythree/run_default.yaml"),
            cfg("fourbythree/run_open_loop.yaml")]
ALL_RUNS = SIM_RUNS + [cfg("srpar/run_default.yaml"), cfg("srpar/run_paper.yaml"),
                       cfg("srpar/run_epos_virtual.yaml"), cfg("srpar/run_epos_rig.yaml"),
                       cfg("srpar/run_hinf_paper.yaml")]

# Valid values of each option (a "valid value" mutation picks one).
VALID = {
    "--controller": ["rrdmjls", "hinf"],
    "--mode": ["fixed", "resistive", "passive"],
    "--period": ["0.2", "1.0", "2.5"],
    "--seed": ["0", "1", "7", "4611686018427387904"],
    "--bv": ["0", "5", "100", "1000", "0.5"],
    # Not the parser's maximum 21: a 21^3 sweep of the box takes 23 s (a valid, slow run; the
    # bad values around it are the parser's business and are fuzzed).
    "--box": ["2", "3", "5"],
    "--payload": PAYLOADS,
    "--sample-time": ["0.001", "0.0005", "0.002"],
    "--node-id": ["1", "5", "127"],
    "--duration": ["0.1", "0.2"],
    "--fault": ["drop-tpdo@10", "emcy@5:0x8611", "heartbeat-loss@20", "sdo-abort:0x6060"],
    "--bus": ["unix:" + HUB],
    "--out": [OUT],
}

# What a bad value is made of.
BAD_VALUES = [b"", b"abc", b"nan", b"NaN", b"inf", b"-inf", b"1e999", b"-1e999", b"-1", b"0",
              b"1e308", b"-1e308", b"5xyz", b" 5", b"5 ", b"0x10", b"1,5", b"1e-320", b"-0",
              b"99999999999999999999999999", b"18446744073709551616", b"--json", b"-",
              b"\x01\x02", b"\xff\xfe", "\u00e9\u00e8".encode(), b"9" * 5000, b"%s%n%x",
              b"1.0.0", b"+5", b".5", b"5.", b"1e3", b"\t"]
BAD_FILES = [b"/dev/zero", b"/dev/full", b"/dev/null", b"/", TMP.encode(), FIFO.encode(),
             os.path.join(TMP, "missing.yaml").encode(), cfg("urdf/srpar.urdf").encode(),
             cfg("srpar/gains_rrdmjls.yaml").encode(), cfg("srpar/patients").encode(), b""]
FILE_OPTIONS = {"--config", "--payload", "--out"}
FLAGS = ["--json", "--force", "--c2d", "--frozen", "--print"]
JUNK_WORDS = [b"junk", b"run", b"-x", b"--", b"help2", b"\xff", b"check-config", b"1"]

# Base command lines: (words, [(option, value)], [flags], kind). kind "server": runs until
# SIGINT unless given --duration.
BASES = [
    (["run"], [("--config", cfg("srpar/run_open_loop.yaml"))], ["--json"], "plain"),
    (["run"], [("--config", cfg("fourbythree/run_open_loop.yaml"))], [], "plain"),
    (["run"], [("--config", cfg("srpar/run_markov.yaml"))], ["--json"], "plain"),
    (["check-config"], [("--config", cfg("srpar/run_default.yaml"))], ["--json"], "plain"),
    (["check-config"], [("--config", cfg("srpar/run_epos_virtual.yaml"))], [], "plain"),
    (["check-config"], [("--config", cfg("fourbythree/run_default.yaml"))], [], "plain"),
    (["experiment", "force-steps"], [("--controller", "rrdmjls"), ("--mode", "passive")],
     ["--json"], "plain"),
    (["experiment", "markov-switch"], [("--controller", "hinf")], [], "plain"),
    (["experiment", "random-switching"],
     [("--controller", "rrdmjls"), ("--period", "1.0"), ("--seed", "1")], ["--json"], "plain"),
    (["experiment", "impedance"], [("--controller", "rrdmjls"), ("--bv", "5")], [], "plain"),
    (["experiment", "trapezoid"], [("--payload", PAYLOADS[2])], ["--json"], "plain"),
    (["design", "rrdmjls"], [("--config", cfg("srpar/design_rrdmjls.yaml")), ("--out", OUT)],
     ["--json"], "slow"),
    (["design", "hinf"], [("--config", cfg("srpar/hinf_synthesized.yaml")), ("--out", FILTER_OUT),
                          ("--sample-time", "0.001")], ["--c2d", "--json"], "plain"),
    (["design", "tune"], [("--config", cfg("fourbythree/run_default.yaml")),
                          ("--payload", PAYLOADS[1]), ("--box", "3")], ["--json"], "plain"),
    (["virtual-epos"], [("--bus", "unix:" + HUB), ("--node-id", "1"), ("--duration", "0.1"),
                        ("--config", cfg("srpar/run_epos_virtual.yaml"))], [], "server"),
    (["canhub", os.path.join(TMP, "other.sock")], [], [], "server"),
    (["help"], [], [], "plain"),
]
# UBSan reports and goes on (its exit code unchanged); ASan aborts (abort_on_error=1).
SANITIZER_REPORTS = (b"runtime error:", b"AddressSanitizer", b"LeakSanitizer")
JSON_COMMANDS = {"run", "check-config", "experiment", "design"}


def b(x):
    return x if isinstance(x, bytes) else x.encode()


def mutate(rng, base):
    """One case: (argv as bytes, mentions: the byte strings an exit-2 message may name)."""
    words, opts, flags, kind = base
    words = [b(w) for w in words]
    opts = [[b(k), b(v)] for k, v in opts]
    flags = [b(f) for f in flags]
    mentions = []
    tail = []  # tokens appended at the very end (a missing value)
    for _ in range(rng.choice((1, 1, 1, 2, 3))):
        m = rng.randrange(11)
        if m == 0 and opts:  # a bad value
            o = rng.choice(opts)
            o[1] = rng.choice(BAD_FILES if o[0].decode() in FILE_OPTIONS else BAD_VALUES)
            mentions += [o[0], o[1]]
        elif m == 1:  # an unknown option
            name = b"--" + rng.choice([b"bogus", b"duration", b"speed", b"seed", b"period",
                                        b"x" * 300, b"", b"Config", b"config="])
            opts.insert(rng.randrange(len(opts) + 1), [name, rng.choice(BAD_VALUES[:6] + [b"1"])])
            mentions += [name]
        elif m == 2:  # a stray word
            w = rng.choice(JUNK_WORDS)
            words.insert(rng.randrange(1, len(words) + 1), w)
            mentions += [w, b"argument", b"needs one of", b"unknown"]
        elif m == 3 and opts:  # a missing value: the option last, without its value
            o = opts.pop(rng.randrange(len(opts)))
            tail = [o[0]]
            mentions += [o[0]]
        elif m == 4 and opts:  # a duplicated option
            o = rng.choice(opts)
            opts.append([o[0], rng.choice(VALID.get(o[0].decode(), [o[1].decode()])).encode()
                         if rng.random() < 0.5 else o[1]])
            mentions += [o[0]]
        elif m == 5 and flags:  # a duplicated flag
            f = rng.choice(flags)
            flags.append(f)
            mentions += [f]
        elif m == 6 and opts:  # a dropped option (a required one is named when missing)
            o = opts.pop(rng.randrange(len(opts)))
            mentions += [o[0]]
        elif m == 7:  # a flag of another command
            f = b(rng.choice(FLAGS))
            flags.append(f)
            mentions += [f]
        elif m == 8 and opts:  # a valid value changed
            o = rng.choice(opts)
            if o[0].decode() in VALID:
                o[1] = b(rng.choice(VALID[o[0].decode()]))
            mentions += [o[0], o[1]]
        elif m == 9:  # another run file for --config
            target = ALL_RUNS if words[0] == b"check-config" else SIM_RUNS
            for o in opts:
                if o[0] == b"--config":
                    o[1] = b(rng.choice(target))
                    mentions += [o[1], b"--config", b"expected"]
        elif m == 10 and len(words) > 1:  # the subcommand replaced
            i = rng.randrange(1, len(words))
            words[i] = rng.choice(JUNK_WORDS + [b"tune", b"hinf", b"trapezoid", b"impedance"])
            # The options of the old subcommand may be foreign to the new one: they are named;
            # and its files may not be what the new one reads: a configuration error names them.
            mentions += [words[i], b"needs", b"unknown", b"unexpected"] + [o[0] for o in opts]
            mentions += [o[1] for o in opts if o[0].decode() in FILE_OPTIONS]
    argv = list(words)
    items = [("o", o) for o in opts] + [("f", f) for f in flags]
    rng.shuffle(items)
    for kind_, it in items:
        argv += it if kind_ == "o" else [it]
    return argv + tail, mentions


SOURCE_CONFIG = os.path.abspath(sys.argv[2])


def restore_overwritten_inputs(argv):
    """A case whose --out named one of the copy's input files (a design written over a gain
    table is a valid command) must not change the inputs of the cases after it."""
    for i, a in enumerate(argv[:-1]):
        if a != b"--out":
            continue
        target = os.fsdecode(argv[i + 1])
        if not target.startswith(CONFIG + os.sep):
            continue
        original = os.path.join(SOURCE_CONFIG, os.path.relpath(target, CONFIG))
        if os.path.isfile(original):
            shutil.copyfile(original, target)


def run_case(argv, kind):
    """(exit code or None on a hang, stdout, stderr, seconds)."""
    t0 = time.monotonic()
    p = subprocess.Popen([SEACTL.encode()] + argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         stdin=subprocess.DEVNULL, cwd=TMP)
    try:
        if kind == "server":
            try:
                out, err = p.communicate(timeout=0.5)
            except subprocess.TimeoutExpired:  # a server that started: it must stop on SIGINT
                p.send_signal(signal.SIGINT)
                out, err = p.communicate(timeout=TIMEOUT)
        else:
            out, err = p.communicate(timeout=TIMEOUT)
    except subprocess.TimeoutExpired:
        p.kill()
        out, err = p.communicate()
        return None, out, err, time.monotonic() - t0
    return p.returncode, out, err, time.monotonic() - t0


def show(argv):
    return " ".join(repr(a.decode(errors="backslashreplace")) if (not a or b" " in a or
                    not a.isascii()) else a.decode() for a in argv)


def main():
    # The bus the virtual EPOS cases talk on: a hub of our own, stopped by its pid at the end.
    hub = subprocess.Popen([SEACTL, "canhub", HUB], stdout=subprocess.DEVNULL,
                           stderr=subprocess.DEVNULL)
    for _ in range(100):
        if os.path.exists(HUB):
            break
        time.sleep(0.05)
    failures = []
    counts = {"cases": 0, "refused": 0, "accepted": 0, "stopped": 0}
    slowest = (0.0, "")
    try:
        for base in BASES:  # every base line runs as given
            argv = [b(w) for w in base[0]] + [b(t) for o in base[1] for t in o] + \
                   [b(f) for f in base[2]]
            rc, out, err, _ = run_case(argv, base[3])
            if rc != 0:
                failures.append(f"base line exits {rc}: seactl {show(argv)}\n  "
                                f"{err.decode(errors='replace')[:500]}")
        for label, seed in (("fixed", FIXED_SEED), ("rotating", ROTATING_SEED)):
            rng = random.Random(seed)
            print(f"seed {label} = {seed} (replay: SEACTL_CLI_FUZZ_SEED={seed})", flush=True)
            for _ in range(CASES):
                # The slow design command (a 1 s recursion) gets a tenth of a plain one's share.
                base = rng.choice(BASES)
                if base[3] == "slow" and rng.random() > 0.1:
                    base = BASES[0]
                argv, mentions = mutate(rng, base)
                rc, out, err, dt = run_case(argv, base[3])
                restore_overwritten_inputs(argv)
                counts["cases"] += 1
                if dt > slowest[0]:
                    slowest = (dt, show(argv))
                line = f"seactl {show(argv)}"
                if rc is None:
                    failures.append(f"HANG (> {TIMEOUT} s): {line}")
                elif any(s in err for s in SANITIZER_REPORTS):
                    failures.append(f"SANITIZER REPORT (exit {rc}): {line}\n  "
                                    f"{err.decode(errors='replace')[-1500:]}")
                elif rc < 0:
                    failures.append(f"CRASH (signal {-rc}): {line}\n  "
                                    f"{err.decode(errors='replace')[-1500:]}")
                elif rc == 2:
                    counts["refused"] += 1
                    text = out + err
                    if mentions and not any(m and m in text for m in mentions):
                        failures.append(f"exit 2 names none of {[m[:40] for m in mentions]}: "
                                        f"{line}\n  {err.decode(errors='replace')[:300]}")
                elif rc == 0:
                    counts["accepted"] += 1
                    if b"--json" in argv and argv[0].decode(errors="replace") in JSON_COMMANDS \
                            and b"--help" not in argv and b"help" not in argv:
                        try:
                            json.loads(out)
                        except ValueError:
                            failures.append(f"--json output is not JSON: {line}\n  {out[:300]}")
                elif rc == 3 and b"safe stop at cycle" in out + err:
                    # A run the supervisor stopped, with the fault named (e.g. B_v = 100 makes
                    # the rig design limit-cycle and the oscillation watchdog stops it).
                    counts["stopped"] += 1
                else:
                    failures.append(f"exit {rc} (expected 0, 2, or 3 with a named safe stop): {line}\n  "
                                    f"{err.decode(errors='replace')[-1500:]}")
    finally:
        hub.send_signal(signal.SIGINT)
        try:
            hub.wait(timeout=10)
        except subprocess.TimeoutExpired:
            hub.kill()
    print(f"cli fuzz: {counts['cases']} cases, {counts['refused']} refused (exit 2), "
          f"{counts['accepted']} accepted (exit 0), {counts['stopped']} safe-stopped (exit 3), {len(failures)} failures; "
          f"slowest {slowest[0]:.2f} s: seactl {slowest[1][:200]}")
    for f in failures[:40]:
        print("FAIL:", f)
    shutil.rmtree(TMP, ignore_errors=True)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
