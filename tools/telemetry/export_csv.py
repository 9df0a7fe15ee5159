#!/usr/bin/env python3
"""Export the cycle samples of a seactl telemetry log to CSV (for PlotJuggler, a spreadsheet).

usage: export_csv.py LOG [--out FILE.csv] [--lcm-python-dir DIR]

One row per cycle sample, one column per field of seactl_lcm.cycle_sample_t, plus t_s (seconds
from the first sample). The generated types are found in the checkout's build by themselves.
"""

from __future__ import annotations

import argparse
import csv
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from decode_log import load_types, samples  # noqa: E402

FIELDS = ["time_ns", "cycle", "mode", "supervisor_state", "fault_flags", "force_reference",
          "spring_force", "ankle_angle", "ankle_velocity", "desired_angle", "motor_angle",
          "motor_velocity", "command", "motor_current", "potentiometer_voltage",
          "encoder_counts", "wake_latency_ns", "compute_ns", "ankle_stiffness", "ankle_damping",
          "ankle_stiffness_bound", "ankle_stiffness_uncertainty", "impedance_fit",
          "patient_torque", "ankle_excitation",
          "impedance_confident"]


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
    t0 = rows[0].time_ns
    with open(out, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["t_s"] + FIELDS)
        for s in rows:
            w.writerow([f"{(s.time_ns - t0) * 1e-9:.6f}"] + [getattr(s, k) for k in FIELDS])
    print(f"wrote {out}: {len(rows)} samples")
    return 0


if __name__ == "__main__":
    sys.exit(main())
