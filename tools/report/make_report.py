#!/usr/bin/env python3
"""The reproduction report: every experiment of both papers, their figures, and our numbers
beside the published ones.

usage: make_report.py [--seactl BUILD/apps/seactl] [--out report] [--work build/report] [--json]

Runs every `seactl experiment` of the two papers with --json (and --log where a figure is drawn
from the run's LCM log) in its own folder under --work, on two presets of the SRPAR:
  reproduction      config/srpar/run_paper.yaml (RR-DMJLS, Table 2) and run_hinf.yaml
                    (H-infinity, synthesized) / run_hinf_paper.yaml (Eq. 53): the paper's
                    design on the paper's idealized drive;
  the product       config/srpar/run_default.yaml: the design seactl ships for the rig;
and the rotary joint's config/fourbythree/run_default.yaml. Then it draws one PNG per paper
figure into --out and writes --out/README.md: for each published number the paper's value,
ours (read from the runs' JSON, never typed in) and why they differ, and what we found wrong in
the papers. A progress line (experiment i of n, elapsed, time left) goes to stderr on a
terminal; nothing with --json (which prints the measured numbers as one JSON object) or when
stderr is not a terminal. Deterministic: the simulated plant is seeded, the clock simulated, so
two runs give the same numbers and the same README.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(REPO, "tools", "telemetry"))
sys.path.insert(0, HERE)
import figures  # noqa: E402
import paper_values as P  # noqa: E402

SRPAR = os.path.join(REPO, "config", "srpar")
ROTARY = os.path.join(REPO, "config", "fourbythree")
MODES = ("fixed", "resistive", "passive")
PAYLOADS = figures.PAYLOADS


class Progress:
    """`[report] experiment 7 of 52 (steps_paper_rrdmjls_fixed), 3 s elapsed, ~19 s left` on
    one terminal line; silent when disabled."""

    def __init__(self, enabled: bool, total: int):
        self.enabled, self.total, self.start, self.done = enabled, total, time.monotonic(), 0

    def step(self, what: str, label: str) -> None:
        if not self.enabled:
            return
        elapsed = time.monotonic() - self.start
        left = (elapsed / self.done * (self.total - self.done)) if self.done else float("nan")
        eta = f"~{left:.0f} s left" if math.isfinite(left) else "estimating"
        line = (f"[report] {what} {self.done + 1} of {self.total} ({label}), "
                f"{elapsed:.0f} s elapsed, {eta}")
        sys.stderr.write("\r\033[K" + line)
        sys.stderr.flush()

    def advance(self) -> None:
        self.done += 1

    def finish(self) -> None:
        if self.enabled:
            sys.stderr.write(f"\r\033[K[report] {self.total} steps in "
                             f"{time.monotonic() - self.start:.0f} s\n")


# The product's chirp amplitudes [N, rad]: small-signal on the rig drive (measured: I2t peak
# 0.087 / 0.060, current RMS over 1 s at most 2.5 / 2.1 A against 5.77 A rated, no sample at
# the current limit; the response in dB is the same at 20, 30 and 50 N to 0.01 dB).
PRODUCT_CHIRP = ("30", "0.05")


def jobs() -> list[dict]:
    """Every run: an id, the seactl arguments, and what it is for."""
    out = []
    rr, hinf, hinf53 = (os.path.join(SRPAR, f) for f in
                        ("run_paper.yaml", "run_hinf.yaml", "run_hinf_paper.yaml"))
    product = os.path.join(SRPAR, "run_default.yaml")

    def add(id_, *args):
        out.append({"id": id_, "args": ["experiment", *args]})

    for preset, cfg in (("paper_rrdmjls", rr), ("paper_hinf", hinf), ("paper_hinf53", hinf53),
                        ("product", product)):
        # The paper's steps are sharp (Sec. 4.1); the product's are blended (issue 21).
        shape = () if preset == "product" else ("--transition", "0")
        for m in MODES + ("resistive-passive",):
            add(f"steps_{preset}_{m}", "force-steps", "--config", cfg, "--mode", m, *shape)
    for preset, cfg in (("paper_rrdmjls", rr), ("paper_hinf", hinf), ("product", product)):
        add(f"markov_{preset}", "markov-switch", "--config", cfg)
        # The paper's chirps (100 N, 0.2 rad) on the paper's idealized drive; the product's on
        # the rig drive at PRODUCT_CHIRP amplitudes, where no limit binds (100 N drives the
        # passive mode's I2t to the fold-back watchdog: not a frequency response).
        force_amp, angle_amp = PRODUCT_CHIRP if preset == "product" else ("100", "0.2")
        add(f"chirp_{preset}", "force-chirp", "--config", cfg, "--amplitude", force_amp)
        add(f"impchirp_{preset}", "impedance-chirp", "--config", cfg, "--amplitude", angle_amp)
        for bv in ("0", "5"):
            add(f"impedance_{preset}_bv{bv}", "impedance", "--config", cfg, "--bv", bv)
    add("chirp_paper_hinf53", "force-chirp", "--config", hinf53)
    add("nyquist", "nyquist", "--velocity-crossover", "10", "--points", "3000")
    add("nyquist_wdv3", "nyquist", "--velocity-crossover", "3", "--box", "1", "--points", "10")
    add("trapezoid_scheduled", "trapezoid")
    add("trapezoid_frozen", "trapezoid", "--frozen")
    for p in PAYLOADS:
        add(f"trapezoid_log_{p}", "trapezoid", "--payload",
            os.path.join(ROTARY, "payloads", f"{p}.yaml"))
    return out


# A chirp on the rig drive is a frequency response only where no limit binds (issue 21): no
# sample at the current limit and the drive's I2t below 0.3 of its fold-back.
SMALL_SIGNAL_I2T = 0.3


def small_signal_violations(results: dict) -> list[tuple[str, str]]:
    out = []
    for rid in ("chirp_product", "impchirp_product"):
        for m in results.get(rid, {}).get("modes", []):
            truth = m.get("run", {}).get("ground_truth") or {}  # the simulated drive's own
            i2t, limited = truth.get("max_i2t_load"), truth.get("current_limited_cycles")
            if i2t is None or i2t >= SMALL_SIGNAL_I2T:
                out.append((rid, f"{m['mode']} I2t peak {i2t} (expected below {SMALL_SIGNAL_I2T})"))
            if limited is None or limited > 0:
                out.append((rid, f"{m['mode']} {limited} samples at the current limit"))
    return out


def run_all(seactl: str, work: str, progress: Progress) -> dict:
    results = {}
    for j in jobs():
        progress.step("experiment", j["id"])
        cwd = os.path.join(work, j["id"])
        os.makedirs(cwd, exist_ok=True)
        for old in os.listdir(cwd):  # no log of an earlier run may stand in for this one
            if old == "build":
                for f in os.listdir(os.path.join(cwd, old)):
                    os.remove(os.path.join(cwd, old, f))
        cmd = [seactl, *j["args"], "--json"]
        if j["args"][1] in ("force-steps", "markov-switch", "impedance"):
            cmd.append("--log")  # the figures draw these from their logs (the chirps' curves
            # come in their JSON; a run file that logs anyway still does)
        p = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True)
        try:
            data = json.loads(p.stdout)
        except json.JSONDecodeError:
            data = {"error": (p.stderr or p.stdout).strip()[:500]}
        data["exit_code"] = p.returncode
        data["_dir"] = cwd
        results[j["id"]] = data
        progress.advance()
    return results


def log_of(r: dict, name: str) -> str | None:
    path = os.path.join(r.get("_dir", ""), "build", f"experiment_{name}.lcmlog")
    return path if os.path.isfile(path) else None


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--seactl", default=os.path.join(REPO, "build", "release", "apps", "seactl"))
    p.add_argument("--out", default=os.path.join(REPO, "report"))
    p.add_argument("--work", default=os.path.join(REPO, "build", "report"))
    p.add_argument("--json", action="store_true")
    a = p.parse_args()
    if not os.access(a.seactl, os.X_OK):
        print(f"make_report.py: {a.seactl}: not built (cmake --preset release && cmake --build "
              "--preset release)", file=sys.stderr)
        return 2
    os.makedirs(a.out, exist_ok=True)
    os.makedirs(a.work, exist_ok=True)
    figs = figures.FIGURES
    progress = Progress(sys.stderr.isatty() and not a.json, len(jobs()) + len(figs))
    results = run_all(a.seactl, a.work, progress)
    with open(os.path.join(a.work, "results.json"), "w") as f:
        json.dump(results, f, indent=1, sort_keys=True)
    drawn = {}
    for name, fn in figs:
        progress.step("figure", name)
        try:
            drawn[name] = fn(results, log_of, a.out)
        except Exception as e:  # a figure that cannot be drawn is reported, not hidden
            drawn[name] = f"not drawn: {type(e).__name__}: {e}"
        progress.advance()
    progress.finish()
    import report_text  # noqa: PLC0415

    md, numbers = report_text.render(results, drawn)
    with open(os.path.join(a.out, "README.md"), "w") as f:
        f.write(md)
    failed = sorted(k for k, v in results.items() if v.get("exit_code") != 0)
    failed += sorted(f"{k} (a limit bound: {why})" for k, why in small_signal_violations(results))
    if a.json:
        print(json.dumps({"ok": not failed, "failed": failed, "numbers": numbers,
                          "figures": drawn}, sort_keys=True))
    elif failed:
        print(f"make_report.py: runs that did not complete: {', '.join(failed)}", file=sys.stderr)
    if not a.json:
        print(f"wrote {os.path.join(a.out, 'README.md')} and {len(drawn)} figures")
    return 0 if not failed else 3


if __name__ == "__main__":
    sys.exit(main())
