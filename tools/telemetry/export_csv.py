#!/usr/bin/env python3
"""Export the cycle samples of a seactl telemetry log to CSV (for PlotJuggler, a spreadsheet).

usage: export_csv.py LOG [--out FILE.csv] [--lcm-python-dir DIR]

One row per cycle sample: t_s (seconds from the run's start: the cycle index times the loop's
period), then the fields of seactl_lcm.cycle_sample_t the log's rig has, each column named with
its unit (SRPAR: force_reference_N, ankle_angle_rad, ...; rotary joint: spring_torque_Nm,
link_angle_rad, link_inertia_kg_m2, ...). The generated types are found in the checkout's build by themselves.
"""

from __future__ import annotations

import argparse
import csv
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from decode_log import load_types, samples  # noqa: E402

# (column, field): the column names carry their units; the rotary joint's reuse of the
# ankle fields is named for what they hold there.
COMMON = [("cycle", "cycle"), ("supervisor_state", "supervisor_state"),
          ("fault_flags", "fault_flags"), ("motor_angle_rad", "motor_angle"),
          ("motor_velocity_rad_per_s", "motor_velocity"), ("motor_current_A", "motor_current"),
          ("encoder_counts", "encoder_counts"), ("wake_latency_ns", "wake_latency_ns"),
          ("compute_ns", "compute_ns")]
SRPAR = [("mode", "mode"), ("force_reference_N", "force_reference"),
         ("spring_force_N", "spring_force"), ("ankle_angle_rad", "ankle_angle"),
         ("ankle_velocity_rad_per_s", "ankle_velocity"), ("desired_angle_rad", "desired_angle"),
         ("command_rad_per_s", "command"), ("potentiometer_voltage_V", "potentiometer_voltage"),
         ("ankle_stiffness_Nm_per_rad", "ankle_stiffness"),
         ("ankle_damping_Nms_per_rad", "ankle_damping"),
         ("ankle_stiffness_bound_Nm_per_rad", "ankle_stiffness_bound"),
         ("ankle_stiffness_uncertainty_Nm_per_rad", "ankle_stiffness_uncertainty"),
         ("impedance_fit", "impedance_fit"), ("patient_torque_Nm", "patient_torque"),
         ("ankle_excitation", "ankle_excitation"), ("impedance_confident", "impedance_confident"),
         ("wall_torque_Nm", "wall_torque")]
ROTARY = [("torque_feedforward_Nm", "force_reference"), ("spring_torque_Nm", "spring_force"),
          ("link_angle_rad", "ankle_angle"), ("link_velocity_rad_per_s", "ankle_velocity"),
          ("desired_angle_rad", "desired_angle"), ("command_Nm", "command"),
          ("link_inertia_kg_m2", "link_inertia"), ("gain_link_inertia_kg_m2", "gain_link_inertia"),
          ("link_inertia_estimate_kg_m2", "link_inertia_estimate"),
          ("link_inertia_confident", "link_inertia_confident")]
RIG_ROTARY = 2  # cycle_sample_t.rig: 1 SRPAR, 2 rotary joint


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("log")
    p.add_argument("--out", help="CSV file (default: the log's name with .csv)")
    p.add_argument("--lcm-python-dir")
    a = p.parse_args()
    rows = samples(a.log, load_types(a.lcm_python_dir))
    if not rows:
        print(f"export_csv.py: {a.log}: no cycle samples", file=sys.stderr)
        return 1
    out = a.out or os.path.splitext(a.log)[0] + ".csv"
    rotary = getattr(rows[0], "rig", 1) == RIG_ROTARY
    columns = COMMON + (ROTARY if rotary else SRPAR)
    # Time from the run's start: cycle k at k T_s (the loop's period, from the samples' stamps).
    last = rows[-1]
    period = ((last.time_ns - rows[0].time_ns) / (last.cycle - rows[0].cycle) * 1e-9
              if last.cycle > rows[0].cycle else 0.0)
    with open(out, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["t_s"] + [c for c, _ in columns])
        for s in rows:
            w.writerow([f"{s.cycle * period:.6f}"] + [getattr(s, k) for _, k in columns])
    print(f"wrote {out}: {len(rows)} samples")
    return 0


if __name__ == "__main__":
    sys.exit(main())
