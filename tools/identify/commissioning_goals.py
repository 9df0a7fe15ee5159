#!/usr/bin/env python3
"""Issue 21's goal table from the files tools/identify/commissioning_goals.sh wrote.

usage: commissioning_goals.py OUTDIR CASE... [--check]

Prints one row per plant. With --check, exits 1 if a goal that is met today is missed (each
named); a goal listed in OPEN (none today) is printed as OPEN and not counted. The drive's
velocity loop x0.3, the last that was open, meets its goals through the drive compensation
(design_rrdmjls_rig.yaml, drive_compensation; docs/identification.md).
The new patient's case also checks `seactl identify patient`: the ankle's stiffness per mode
within 5 % of the simulated person's, inside its interval.
"""
import json
import sys
from pathlib import Path

RATED_CURRENT_A = 5.77  # config/srpar/platform.yaml, drive.rated_current
TRACKING_GOAL_N = 1.5  # the default run's goal
OVERSHOOT_GOAL = 3.0  # per cent
RISE_GOAL_S = 0.040  # 10-90 %
# The plant of each case: samples of transport delay added, K_s [N/m].
PLANT = {
    "shipped": (0, 320000.0),
    "delay_plus_1": (1, 320000.0),
    "delay_plus_2": (2, 320000.0),
    "ks_x1.4": (0, 448000.0),
    "vel_loop_x0.3": (0, 320000.0),
    "vel_loop_x3": (0, 320000.0),
    "half_stiffness_patient": (0, 320000.0),
}
# The shipped gains are off on these plants: verify must fail them. On the others the shipped
# design still holds (one more sample reads as 15 deg at 48 Hz, inside the 15 deg + 3 SE; a
# 1.4 times stiffer spring changes the loop by 0.6 dB: its calibration, which the loop's own
# sensor cannot see, is the identification's business; a softer patient is inside the
# design's ranges).
SHIPPED_OFF = {"delay_plus_2", "vel_loop_x0.3", "vel_loop_x3"}
OPEN: set = set()
# The simulated person's ankle stiffness per mode [N m/rad] where the case measures the patient
# (config/srpar/simulated/table1_subject_half_stiffness.yaml).
PATIENT = {"half_stiffness_patient": {"resistive": 100.0, "passive": 10.0}}


def load(p):
    try:
        return json.loads(Path(p).read_text())
    except (OSError, ValueError):
        return None


def main(argv):
    check = "--check" in argv
    args = [a for a in argv if a != "--check"]
    out, cases = Path(args[0]), args[1:]
    failures, open_ = [], []

    def goal(case, what, ok, text):
        if ok:
            return
        if (case, what) in OPEN:
            open_.append(f"{case}: {what}: {text}")
        else:
            failures.append(f"{case}: {what}: {text}")

    base_delay = None
    print(f"{'plant':24} | {'identified: delay, K_s, bandwidth':36} | {'verify, shipped':26} | "
          f"{'redesign: tracking, current rms/peak, limited, I2t':48} | {'verify, redesign':26} | "
          "steps f/r/p: overshoot, rise")
    for c in cases:
        d = out / c
        ident = load(d / "id.json")
        run = load(d / "run.json")
        vs, vi = load(d / "verify_shipped.json"), load(d / "verify_id.json")
        steps = {m: load(d / f"steps_{m}.json") for m in ("fixed", "resistive", "passive")}
        if ident is None or run is None:
            failures.append(f"{c}: no identification or no run (see {d})")
            continue
        dr = ident["drive"]
        delay = dr["equivalent_delay_s"]["value"] / 1e-3
        ks = ident["motor_load"]["spring_stiffness_n_m"]["value"]
        added, ks_true = PLANT[c]
        if c == "shipped":
            base_delay = delay
        if base_delay is not None and c.startswith("delay_"):
            goal(c, "delay", abs(delay - base_delay - added) <= 0.5,
                 f"{delay - base_delay:.3f} samples more than the shipped plant's, {added} added")
        goal(c, "K_s", abs(ks / ks_true - 1.0) <= 0.05, f"{ks:.0f} N/m for {ks_true:.0f}")
        goal(c, "identification limits", not ident["limits_bound"], ident.get("limits", ""))

        def verdict(v):
            if v is None:
                return "no verdict"
            modes = v["modes"].values()
            return "%s %.2f dB %.1f deg" % ("PASS" if v["pass"] else "FAIL",
                                            max(abs(m["worst_gain_error_db"]) for m in modes),
                                            max(abs(m["worst_phase_error_deg"]) for m in modes))

        goal(c, "verify (shipped gains)", vs is not None and vs["pass"] == (c not in SHIPPED_OFF),
             verdict(vs) + (" (the shipped gains are off here)" if c in SHIPPED_OFF else ""))
        goal(c, "verify (redesign)", vi is not None and vi["pass"], verdict(vi))

        patient_text = ""
        if c in PATIENT:
            pj = load(d / "patient.json")
            goal(c, "identify patient", pj is not None and pj["ok"],
                 "no result" if pj is None else "refused")
            for mode, truth in PATIENT[c].items():
                if pj is None or mode not in pj["modes"]:
                    continue
                k = pj["modes"][mode]["stiffness_n_m_rad"]
                goal(c, f"patient K_h {mode}",
                     abs(k["value"] / truth - 1.0) <= 0.05 and abs(k["value"] - truth) <= k["ci95"],
                     f"{k['value']:.3f} +- {k['ci95']:.3f} N m/rad for {truth}")
                patient_text += f" {mode} K_h {k['value']:.2f} +- {k['ci95']:.2f} ({truth:g})"
        m, g = run["measured"], run["ground_truth"]
        track = m["force_tracking_rms_error_n"]
        goal(c, "run completed", run["completed"], run.get("stop_reason", ""))
        goal(c, "tracking", track <= TRACKING_GOAL_N, f"{track:.3f} N")
        goal(c, "current limit", g["current_limited_cycles"] == 0,
             f"{g['current_limited_cycles']} cycles at the current limit")
        goal(c, "RMS current", m["rms_drive_current_a"] < RATED_CURRENT_A,
             f"{m['rms_drive_current_a']:.3f} A rms")
        goal(c, "I2t", g["max_i2t_load"] < 0.3, f"I2t {g['max_i2t_load']:.3f}")
        step_text = []
        for mode, s in steps.items():
            if s is None:
                failures.append(f"{c}: steps {mode}: no result")
                step_text.append("?")
                continue
            os_, rise = max(s["overshoots_percent"]), max(s["rise_times_s"])
            bound = s["command_limited_samples"] + s["current_limited_samples"]
            goal(c, f"steps {mode}",
                 os_ <= OVERSHOOT_GOAL and rise <= RISE_GOAL_S and bound == 0 and s["completed"],
                 f"overshoot {os_:.2f} %, rise {1e3 * rise:.0f} ms, {bound} samples at a limit")
            wall = " wall" if s.get("max_abs_wall_torque_n_m", 0.0) > 0.0 else ""
            step_text.append(f"{os_:.1f} % {1e3 * rise:.0f} ms{wall}")
        print(f"{c:24} | {delay:6.3f} smp, {ks:6.0f} N/m, {dr['bandwidth_hz']['value']:5.1f} Hz | "
              f"{verdict(vs):26} | {track:.3f} N, {m['rms_drive_current_a']:.3f}/"
              f"{m['max_abs_drive_current_a']:5.2f} A, {g['current_limited_cycles']} cyc, "
              f"I2t {g['max_i2t_load']:.3f} | {verdict(vi):26} | " + " / ".join(step_text))
        if patient_text:
            print(f"{'':24} | identify patient:{patient_text} N m/rad")
    for t in open_:
        print("OPEN (issue 21):", t)
    for t in failures:
        print("MISSED:", t)
    if check and failures:
        return 1
    if check:
        print("commissioning_goals: PASS")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
