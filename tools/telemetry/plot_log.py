#!/usr/bin/env python3
"""Plot a seactl telemetry log as the papers' figures do, to a PNG.

usage: plot_log.py LOG [--out FILE.png] [--title TEXT] [--lcm-python-dir DIR]

Five panels against time: the force reference F_d and the measured spring force F_s (Figs. 6-8
of the SRPAR paper); the ankle (link) angle and its desired trajectory (Figs. 10-12); the Markov
mode the controller used (the detector's decision) and the supervisor's state; the detector's
estimates, the patient's ankle stiffness K_h-hat (where the estimate is confident, in a band of
its uncertainty wherever the ankle moves) and torque tau_h-hat; the command written to the drive and the motor current the drive reports, which is
what a drive engineer reads first (a command that chatters, a current at its limit). Needs
matplotlib (in the project's .venv).
"""

from __future__ import annotations

import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from decode_log import load_types, samples  # noqa: E402


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("log")
    p.add_argument("--out", help="PNG file (default: the log's name with .png)")
    p.add_argument("--title")
    p.add_argument("--lcm-python-dir")
    a = p.parse_args()
    rows = samples(a.log, load_types(a.lcm_python_dir))
    if not rows:
        print(f"plot_log.py: {a.log}: no cycle samples", file=sys.stderr)
        return 1
    import matplotlib  # noqa: PLC0415

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt  # noqa: PLC0415

    t0 = rows[0].time_ns
    t = [(s.time_ns - t0) * 1e-9 for s in rows]
    col = lambda name: [getattr(s, name) for s in rows]  # noqa: E731
    fig, ax = plt.subplots(5, 1, sharex=True, figsize=(10, 11), constrained_layout=True)
    ax[0].plot(t, col("force_reference"), label="F_d (reference)", lw=1.2)
    ax[0].plot(t, col("spring_force"), label="F_s (measured)", lw=0.8, alpha=0.8)
    ax[0].set_ylabel("force [N]")
    ax[0].legend(loc="upper right")
    ax[1].plot(t, col("desired_angle"), label="desired", lw=1.2)
    ax[1].plot(t, col("ankle_angle"), label="measured", lw=0.8, alpha=0.8)
    ax[1].set_ylabel("angle [rad]")
    ax[1].legend(loc="upper right")
    ax[2].step(t, col("mode"), where="post", label="mode (1 fixed, 2 resistive, 3 passive)")
    ax[2].step(t, col("supervisor_state"), where="post", label="supervisor (1 running, 2 stopping, 3 stopped, 4 releasing)",
               alpha=0.7)
    ax[2].set_ylim(-0.2, 4.5)
    ax[2].set_yticks([0, 1, 2, 3, 4])
    ax[2].legend(loc="upper right")
    nan = float("nan")
    stiffness = [s.ankle_stiffness if s.impedance_confident else nan for s in rows]
    # The uncertainty band (the patient's drifting push and one standard error) wherever the
    # ankle moves; logs from before the field have no band.
    if rows and hasattr(rows[0], "ankle_stiffness_uncertainty"):
        moving = [s.ankle_excitation == 1 for s in rows]
        lo = [s.ankle_stiffness - s.ankle_stiffness_uncertainty if m else nan
              for s, m in zip(rows, moving)]
        hi = [s.ankle_stiffness + s.ankle_stiffness_uncertainty if m else nan
              for s, m in zip(rows, moving)]
        ax[3].fill_between(t, lo, hi, color="tab:purple", alpha=0.15, lw=0,
                           label="K_h-hat +- uncertainty (moving)")
    ax[3].plot(t, stiffness, label="K_h-hat (confident)", lw=0.8, color="tab:purple")
    ax[3].set_ylabel("K_h-hat [N m/rad]")
    ax3e = ax[3].twinx()
    ax3e.plot(t, col("patient_torque"), label="tau_h-hat", lw=0.6, color="tab:olive", alpha=0.8)
    ax3e.set_ylabel("tau_h-hat [N m]", color="tab:olive")
    handles, labels = ax[3].get_legend_handles_labels()
    handles_e, labels_e = ax3e.get_legend_handles_labels()
    ax[3].legend(handles + handles_e, labels + labels_e, loc="upper right")
    ax[4].plot(t, col("command"), label="command", lw=0.6, color="tab:blue")
    ax[4].set_ylabel("command [rad/s | N m]")
    ax4 = ax[4].twinx()
    ax4.plot(t, col("motor_current"), label="motor current", lw=0.6, color="tab:red", alpha=0.7)
    ax4.set_ylabel("current [A]", color="tab:red")
    ax[4].set_xlabel("time [s]")
    lines = ax[4].get_lines() + ax4.get_lines()
    ax[4].legend(lines, [ln.get_label() for ln in lines], loc="upper right")
    for x in ax:
        x.grid(True, alpha=0.3)
    fig.suptitle(a.title or os.path.basename(a.log))
    out = a.out or os.path.splitext(a.log)[0] + ".png"
    fig.savefig(out, dpi=110)
    print(f"wrote {out}: {len(rows)} samples over {t[-1]:.2f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
