"""Part A of the EPOS process tests: `seactl run --json` on backend epos against backend sim.

usage: compare_epos_runs.py EPOS.json SIM.json DRIVE.json LABEL KEY=REL... [--report TEXT]...
Each KEY of "measured" must agree within REL (relative to the sim run); the epos run must have
completed on backend epos, the virtual drive must have had every SYNC's RPDO, and each TEXT
must stand in the epos run's backend report. Exit 0 if all hold.
"""
import json
import sys


def main(argv):
    e, s, v = (json.load(open(p)) for p in argv[1:4])
    label = argv[4]
    checks, reports = [], []
    rest = argv[5:]
    while rest:
        a = rest.pop(0)
        if a == "--report":
            reports.append(rest.pop(0))
        else:
            key, rel = a.split("=")
            checks.append((key, float(rel)))
    fe, fs = e["measured"], s["measured"]
    print(f"A. {label}:")
    ok = True
    for key, rel in checks:
        a, b = fe[key], fs[key]
        good = abs(a - b) <= rel * abs(b)
        print(f"  {key}: epos {a:.5f}  sim {b:.5f}  (tolerance {100 * rel:.1f} %) "
              f"{'ok' if good else 'FAIL'}")
        ok &= good
    print(f"  virtual drive: {v['syncs']} SYNCs, {v['missed_rpdos']} without their RPDO")
    ok &= e["completed"] and v["missed_rpdos"] == 0 and e["backend"] == "epos"
    for text in reports:
        good = text in e["backend_report"]
        print(f"  backend report has '{text}': {'ok' if good else 'FAIL'}")
        ok &= good
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
