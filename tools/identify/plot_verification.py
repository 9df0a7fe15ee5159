#!/usr/bin/env python3
"""Plot a verification (`seactl verify --out VERIFY.yaml`): per mode, the force loop F_s/F_d
measured at each line of the multisine, with its 95 % band, beside the design's prediction,
magnitude and phase, and the verdict. The rotary joint's (rig: fourbythree_joint): its tracking
q/q_d, beside the joint file's model simulated and the tuning rules' linear loop.

usage: plot_verification.py VERIFY.yaml --out VERIFY.png
"""
import argparse
import math
import sys

import yaml

from plot_identification import unwrap  # this script's directory is on sys.path


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("verification")
    ap.add_argument("--out", required=True)
    a = ap.parse_args(argv)
    with open(a.verification) as f:
        doc = yaml.safe_load(f)
    if not isinstance(doc, dict) or doc.get("kind") != "seactl_verification":
        sys.exit(f"{a.verification}: not a verification written by `seactl verify`")
    rotary = doc.get("rig") == "fourbythree_joint"
    if rotary:
        # One column: the tracking, its prediction the joint file's model simulated (its own
        # standard error added to the band), the rules' linear loop beside it.
        modes = {"q / q_d": {"lines": doc.get("lines") or [], "pass": doc["pass"]}}
    else:
        modes = doc["modes"]
    if not modes or any(not m.get("lines") for m in modes.values()):
        sys.exit(f"{a.verification}: a mode has no measured lines (its run stopped or a limit "
                 "bound): nothing to plot")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, len(modes), sharex=True, figsize=(max(4.6 * len(modes), 8.0), 6.5),
                             squeeze=False)
    tol = doc["tolerance"]
    for c, (name, m) in enumerate(modes.items()):
        rows = m["lines"]
        f = [r[0] for r in rows]
        g = [complex(r[1], r[2]) for r in rows]
        se = [r[3] for r in rows]
        p = [complex(r[4], r[5]) for r in rows]
        ax1, ax2 = axes[0][c], axes[1][c]
        lo = [max(abs(x) - 1.96 * s, 1e-6) for x, s in zip(g, se)]
        hi = [abs(x) + 1.96 * s for x, s in zip(g, se)]
        ax1.fill_between(f, [20 * math.log10(v) for v in lo], [20 * math.log10(v) for v in hi],
                         color="C0", alpha=0.25, label="measured, 95 %")
        ax1.semilogx(f, [20 * math.log10(abs(x)) for x in g], "o", ms=3, color="C0",
                     label="measured")
        ax1.semilogx(f, [20 * math.log10(abs(x)) for x in p], "-", color="C1",
                     label="the files' joint, simulated" if rotary else "design's prediction")
        if rotary:
            lin = [complex(r[7], r[8]) for r in rows]
            ax1.semilogx(f, [20 * math.log10(abs(x)) for x in lin], "--", color="0.4",
                         label="tuning rules' linear loop")
        band = [20 * math.log10(abs(x)) for x in p]
        ax1.fill_between(f, [b - tol["gain_db"] for b in band], [b + tol["gain_db"] for b in band],
                         color="C1", alpha=0.12, label=f"+-{tol['gain_db']} dB")
        ax1.axvline(tol["to_hz"], color="0.6", ls=":")
        ax1.set_title(f"{name}: {'PASS' if m['pass'] else 'FAIL'}",
                      color="C2" if m["pass"] else "C3")
        ax1.grid(True, which="both", alpha=0.3)
        ax2.semilogx(f, [math.degrees(v) for v in unwrap([math.atan2(x.imag, x.real) for x in g])],
                     "o", ms=3, color="C0", label="measured")
        ph = [math.degrees(v) for v in unwrap([math.atan2(x.imag, x.real) for x in p])]
        ax2.semilogx(f, ph, "-", color="C1",
                     label="the files' joint, simulated" if rotary else "design's prediction")
        if rotary:
            ax2.semilogx(f, [math.degrees(v) for v in
                             unwrap([math.atan2(x.imag, x.real) for x in lin])], "--",
                         color="0.4", label="tuning rules' linear loop")
        ax2.fill_between(f, [v - tol["phase_deg"] for v in ph], [v + tol["phase_deg"] for v in ph],
                         color="C1", alpha=0.12, label=f"+-{tol['phase_deg']} deg")
        ax2.axvline(tol["to_hz"], color="0.6", ls=":")
        ax2.set_xlabel("frequency [Hz]")
        ax2.grid(True, which="both", alpha=0.3)
        if c == 0:
            ax1.set_ylabel("|q / q_d| [dB]" if rotary else "|F_s / F_d| [dB]")
            ax2.set_ylabel("phase [deg]")
            ax1.legend(fontsize=7)
            ax2.legend(fontsize=7)
    against = f"its files' joint ({doc['payload']})" if rotary else doc["design"]
    title = (f"seactl verify: {doc['run_file']} ({doc['backend']}) against {against}: "
             f"{'PASS' if doc['pass'] else 'FAIL'}")
    if rotary and "crosses_gap" in doc:
        # Whether the spring's torque changed sign over a period: the backlash's or the loop's.
        lo, hi = doc["spring_torque_nm"]
        title += (f"\nspring torque {lo:+.2f} to {hi:+.2f} N m (preload {doc['preload_nm']:g} "
                  f"N m): {'crosses' if doc['crosses_gap'] else 'one side of'} the backlash's gap")
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(a.out, dpi=110)
    print(f"wrote {a.out}")


if __name__ == "__main__":
    main()
