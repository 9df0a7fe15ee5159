#!/usr/bin/env python3
"""Plot a seactl telemetry log as the papers' figures do, to a PNG (SRPAR or rotary joint).

usage: plot_log.py LOG [--out FILE.png] [--title TEXT] [--lcm-python-dir DIR]

Five panels against time: the force reference F_d and the measured spring force F_s (Figs. 6-8
of the SRPAR paper); the ankle (link) angle and its desired trajectory (Figs. 10-12); the Markov
mode the controller used (the detector's decision) and the supervisor's state; the detector's
estimates, the patient's ankle stiffness K_h-hat (where the estimate is confident, in a band of
its uncertainty wherever the ankle moves) and torque tau_h-hat; the command written to the drive and the motor current the drive reports, which is
what a drive engineer reads first (a command that chatters, a current at its limit). Needs
matplotlib (apt install python3-matplotlib, or the project's .venv).
"""

from __future__ import annotations

import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from decode_log import load_types, require, samples  # noqa: E402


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
    matplotlib = require("matplotlib", "python3-matplotlib", "matplotlib")
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt  # noqa: PLC0415

    t0 = rows[0].time_ns
    t = [(s.time_ns - t0) * 1e-9 for s in rows]
    col = lambda name: [getattr(s, name) for s in rows]  # noqa: E731
    if getattr(rows[0], "rig", 1) == RIG_ROTARY:
        fig = plot_rotary(plt, t, rows, col)
    else:
        fig = plot_srpar(plt, t, rows, col)
    fig.suptitle(a.title or os.path.basename(a.log))
    out = a.out or os.path.splitext(a.log)[0] + ".png"
    fig.savefig(out, dpi=110)
    print(f"wrote {out}: {len(rows)} samples over {t[-1]:.2f} s")
    return 0


RIG_ROTARY = 2  # cycle_sample_t.rig: 1 SRPAR, 2 rotary joint
SUPERVISOR = "supervisor (1 running, 2 stopping, 3 stopped, 4 releasing)"


def command_and_current(ax, t, col, label: str, unit: str):
    """The last panel of either layout: what was written to the drive and the current the drive
    reports (what a drive engineer reads first), and the grid of every panel."""
    ax[-1].plot(t, col("command"), label=label, lw=0.6, color="tab:blue")
    ax[-1].set_ylabel(unit)
    cur = ax[-1].twinx()
    cur.plot(t, col("motor_current"), label="motor current", lw=0.6, color="tab:red", alpha=0.7)
    cur.set_ylabel("current [A]", color="tab:red")
    ax[-1].set_xlabel("time [s] from the run's start")
    lines = ax[-1].get_lines() + cur.get_lines()
    ax[-1].legend(lines, [ln.get_label() for ln in lines], loc="upper right")
    for x in ax:
        x.grid(True, alpha=0.3)


def plot_rotary(plt, t, rows, col):
    """The rotary joint: link position and its error, motor velocity, torques in N m, the link
    inertia (the payload schedule, the gains' J_l, the estimate), the command and the current."""
    fig, ax = plt.subplots(5, 1, sharex=True, figsize=(10, 11), constrained_layout=True)
    ax[0].plot(t, col("desired_angle"), label="q_d (desired)", lw=1.2)
    ax[0].plot(t, col("ankle_angle"), label="q (link, measured)", lw=0.8, alpha=0.8)
    ax[0].set_ylabel("link angle [rad]")
    ax[0].legend(loc="upper right")
    err = ax[0].twinx()
    err.plot(t, [(s.desired_angle - s.ankle_angle) * 1e3 for s in rows], color="tab:red", lw=0.6,
             alpha=0.7, label="q_d - q")
    err.set_ylabel("error q_d - q [mrad]", color="tab:red")
    ax[1].plot(t, col("motor_velocity"), label="motor velocity (theta', drive)", lw=0.8)
    ax[1].plot(t, col("ankle_velocity"), label="link velocity q'", lw=0.8, alpha=0.8)
    ax[1].set_ylabel("velocity [rad/s]")
    ax[1].legend(loc="upper right")
    ax[2].plot(t, col("spring_force"), label="spring torque (measured)", lw=0.8)
    ax[2].plot(t, col("force_reference"), label="J_l q_d'' (feedforward)", lw=0.8, alpha=0.8)
    ax[2].set_ylabel("torque [N m]")
    ax[2].legend(loc="upper right")
    nan = float("nan")
    ax[3].step(t, col("link_inertia"), where="post", label="J_l (payload schedule)", lw=1.2)
    ax[3].step(t, col("gain_link_inertia"), where="post", label="J_l of the gains", lw=0.8)
    ax[3].plot(t, [s.link_inertia_estimate if s.link_inertia_confident else nan for s in rows],
               label="J_l-hat (confident)", lw=0.8, color="tab:purple")
    ax[3].set_ylabel("link inertia [kg m^2]")
    sup = ax[3].twinx()
    sup.step(t, col("supervisor_state"), where="post", color="tab:gray", alpha=0.6,
             label=SUPERVISOR)
    sup.set_ylim(-0.2, 4.5)
    sup.set_yticks([0, 1, 2, 3, 4])
    sup.set_ylabel("supervisor", color="tab:gray")
    handles, labels = ax[3].get_legend_handles_labels()
    handles_s, labels_s = sup.get_legend_handles_labels()
    ax[3].legend(handles + handles_s, labels + labels_s, loc="upper right", fontsize=8)
    command_and_current(ax, t, col, "torque command", "command [N m]")
    return fig


def plot_srpar(plt, t, rows, col):
    """The SRPAR: the papers' figures (force, angle, mode), the detector's estimates, the
    command and the current."""
    fig, ax = plt.subplots(5, 1, sharex=True, figsize=(10, 11), constrained_layout=True)
    ax[0].plot(t, col("force_reference"), label="F_d (reference)", lw=1.2)
    ax[0].plot(t, col("spring_force"), label="F_s (measured)", lw=0.8, alpha=0.8)
    ax[0].set_ylabel("force [N]")
    ax[0].legend(loc="upper right")
    ax[1].plot(t, col("desired_angle"), label="desired", lw=1.2)
    ax[1].plot(t, col("ankle_angle"), label="measured", lw=0.8, alpha=0.8)
    ax[1].set_ylabel("ankle angle [rad]")
    ax[1].legend(loc="upper right")
    ax[2].step(t, col("mode"), where="post", label="mode (1 fixed, 2 resistive, 3 passive)")
    ax[2].step(t, col("supervisor_state"), where="post", label=SUPERVISOR, alpha=0.7)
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
    # The axis fits the confident estimate: an estimate's uncertainty right after it starts (or
    # while the ankle barely moves) is orders of magnitude wider and would flatten it.
    confident = [v for v in stiffness if v == v]
    if confident:
        low, high = min(confident), max(confident)
        pad = 0.2 * (high - low) + 1.0
        ax[3].set_ylim(low - pad, high + pad)
    ax[3].set_ylabel("K_h-hat [N m/rad]")
    ax3e = ax[3].twinx()
    ax3e.plot(t, col("patient_torque"), label="tau_h-hat", lw=0.6, color="tab:olive", alpha=0.8)
    # The prescription's virtual wall (0 between the walls; logs from before the field: none).
    if rows and hasattr(rows[0], "wall_torque"):
        ax3e.plot(t, col("wall_torque"), label="tau_w (virtual wall)", lw=0.8, color="tab:red",
                  alpha=0.8)
    ax3e.set_ylabel("tau_h-hat, tau_w [N m]", color="tab:olive")
    handles, labels = ax[3].get_legend_handles_labels()
    handles_e, labels_e = ax3e.get_legend_handles_labels()
    ax[3].legend(handles + handles_e, labels + labels_e, loc="upper right")
    command_and_current(ax, t, col, "command", "command [rad/s]")
    return fig


if __name__ == "__main__":
    sys.exit(main())
