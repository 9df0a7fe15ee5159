#!/usr/bin/env python3
"""ctest: runs tools/telemetry/decode_log.py (text and --json) on the log that the fixture test
telemetry.python_decode.write_log wrote with seactl_telemetry_udpm_publisher:
    --count 1000 --skip 100 --skip 500 --skip 501 --status-every 100 --event-every 250
and checks the counts, the first/last cycle and the missing cycles. Also checks the decoder on
a hand-made log (a truncated last event, a foreign message) and --expect-cycles.

usage: check_decode_log.py DECODE_LOG_PY LOG   (PYTHONPATH: the generated python dir)
"""
import json
import os
import struct
import subprocess
import sys
import tempfile


def run(decoder, *args):
    return subprocess.run([sys.executable, decoder, *args], capture_output=True, text=True)


def fail(msg, proc=None):
    print(f"FAIL: {msg}")
    if proc is not None:
        print(f"--- exit {proc.returncode}\n--- stdout\n{proc.stdout}\n--- stderr\n{proc.stderr}")
    sys.exit(1)


def check(cond, msg, proc=None):
    if not cond:
        fail(msg, proc)
    print(f"ok: {msg}")


def main():
    decoder, log = sys.argv[1], sys.argv[2]

    p = run(decoder, "--json", log)
    check(p.returncode == 0, "decode_log.py --json exits 0", p)
    s = json.loads(p.stdout)
    print(json.dumps({k: s[k] for k in ("events", "channels", "messages")}))
    check(s["channels"] == {"SEACTL_SAMPLE": 997, "SEACTL_STATUS": 10, "SEACTL_EVENT": 4},
          f"counts per channel {s['channels']}")
    check(s["messages"] == {"sample": 997, "status": 10, "event": 4}, "counts per type")
    check(s["events"] == 1011 and not s["undecoded"] and not s["warnings"], "nothing undecoded")
    sm = s["samples"]
    check(sm["first_cycle"] == 0 and sm["last_cycle"] == 999, "first cycle 0, last 999")
    check(sm["missing"] == [100, 500, 501] and sm["missing_count"] == 3, f"missing {sm['missing']}")
    check(sm["missing_ranges"] == [[100, 100], [500, 501]], "missing ranges")
    check(not sm["duplicates"] and sm["out_of_order"] == 0, "no duplicates, in order")
    check(s["last_status"]["cycles"] == 900 and s["last_status"]["config_hash"] == "0123456789abcdef",
          "last status decoded")
    check([e["cycle"] for e in s["event_list"]] == [0, 250, 500, 750] and
          s["event_list"][1]["text"] == "event at cycle 250", "events decoded")
    check(not s["complete"], "a log with gaps is not complete")

    p = run(decoder, log)
    check(p.returncode == 0 and "missing: 3 cycles: 100, 500-501" in p.stdout
          and "SEACTL_SAMPLE: 997" in p.stdout, "text summary", p)

    p = run(decoder, "--expect-cycles", "0:999", log)
    check(p.returncode == 1 and "3 missing" in p.stderr, "--expect-cycles 0:999 fails on the gaps", p)
    p = run(decoder, "--expect-cycles", "0:99", "--json", log)
    check(p.returncode == 1 and len(json.loads(p.stdout)["samples"]["unexpected"]) == 897,
          "--expect-cycles 0:99 fails on cycles outside the range", p)

    # A hand-made log: two good samples copied from the real log, a foreign message, garbage and
    # a truncated last event.
    with open(log, "rb") as f:
        data = f.read()
    hdr = struct.Struct(">IqqII")
    events, pos = [], 0
    while pos < len(data) and len(events) < 2:
        sync, num, ts, cl, dl = hdr.unpack_from(data, pos)
        end = pos + hdr.size + cl + dl
        if data[pos + hdr.size:pos + hdr.size + cl] == b"SEACTL_SAMPLE":
            events.append(data[pos:end])
        pos = end
    foreign = hdr.pack(0xEDA1DA01, 99, 1, 5, 12) + b"OTHER" + b"\x01" * 12
    with tempfile.TemporaryDirectory() as d:
        odd = os.path.join(d, "odd.lcmlog")
        with open(odd, "wb") as f:
            f.write(events[0] + b"junk" + foreign + events[1] + events[1][:-7])
        p = run(decoder, "--json", odd)
        check(p.returncode == 0, "hand-made log decodes", p)
        o = json.loads(p.stdout)
        check(o["messages"]["sample"] == 2 and o["undecoded"] == {"OTHER": 1}, "foreign message counted")
        check(len(o["warnings"]) == 2, f"junk and truncation reported: {o['warnings']}")
        p = run(decoder, "--expect-cycles", "0:1", odd)
        check(p.returncode == 1, "warnings make --expect-cycles fail", p)
    print("all decode_log.py checks passed")


if __name__ == "__main__":
    main()
