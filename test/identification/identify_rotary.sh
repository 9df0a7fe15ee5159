#!/usr/bin/env bash
# seactl identify on the rotary joint (issue 21, item 1): the run file's trapezoid, the link's
# J_l (with its payload), h and backlash written to the file; the SRPAR's multisine options are
# refused, and so is an --out that is one of the run's own files. Then design tune
# --identified (item 2): the tuning rules on the measured link.
# usage: identify_rotary.sh SEACTL CONFIG_DIR
set -u
seactl=$1
cfg=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

"$seactl" identify --config "$cfg/fourbythree/run_default.yaml" --out "$work/id.yaml" \
  > "$work/out.txt" 2>&1 || { cat "$work/out.txt"; fail "identify exited $?"; }
cat "$work/out.txt"
grep -q "^rig: fourbythree_joint" "$work/id.yaml" || fail "the file names no rotary joint"
# The run file's payload is the 0.5 kg disk: J_l 0.740 kg m^2 (Table 11). The goal: 5 %.
python3 - "$work/id.yaml" <<'PY' || fail "the identification's figures"
import re, sys
text = open(sys.argv[1]).read()
def value(key):
    m = re.search(r"^  " + key + r": \{value: ([-0-9.e+]+), ci95: ([-0-9.e+]+)\}", text, re.M)
    if not m:
        sys.exit(f"no {key} in the file")
    return float(m.group(1)), float(m.group(2))
jl, jl_ci = value("inertia")
h, h_ci = value("spring_damping")
b, b_ci = value("backlash")
print(f"J_l {jl} +- {jl_ci}, h {h} +- {h_ci}, backlash {b} +- {b_ci}")
ok = abs(jl / 0.740 - 1) <= 0.05 and abs(jl - 0.740) <= jl_ci + 1e-4
ok = ok and abs(h / 7.8928 - 1) <= 0.05 and abs(b - 0.015) <= b_ci
# The motor's side (the joint file's J_m, f_m and Sec. 4's C_m), after the link in the file.
motor = text[text.index("\nmotor:"):]
def motor_value(key):
    m = re.search(r"^  " + key + r": \{value: ([-0-9.e+]+), ci95: ([-0-9.e+]+)\}", motor, re.M)
    if not m:
        sys.exit(f"no motor {key} in the file")
    return float(m.group(1)), float(m.group(2))
for key, truth in (("inertia", 0.883024), ("viscous_friction", 6.966257),
                   ("coulomb_friction", 2.3)):
    v, ci = motor_value(key)
    print(f"motor {key} {v} +- {ci} (the joint file's {truth})")
    ok = ok and abs(v - truth) <= ci + 1e-6 and abs(v / truth - 1) <= 0.05
sys.exit(0 if ok else 1)
PY
"$seactl" identify --config "$cfg/fourbythree/run_default.yaml" --rms 2 > "$work/e1.txt" 2>&1
[[ $? -eq 2 ]] && grep -q "trapezoid" "$work/e1.txt" || { cat "$work/e1.txt"; fail "--rms on the rotary joint was not refused"; }
"$seactl" identify --config "$cfg/fourbythree/run_default.yaml" \
  --out "$cfg/fourbythree/joint1.yaml" > "$work/e2.txt" 2>&1
[[ $? -eq 2 ]] || { cat "$work/e2.txt"; fail "an --out that is the run's joint file was not refused"; }
# design tune from the identification: the tuning rules on the measured J_l and h. The joint
# mounts the run file's payload, so the gains are the payload file's within the fit's 0.01 %.
"$seactl" design tune --identified "$work/id.yaml" --json > "$work/tune_id.json" 2> "$work/tune_id.err" \
  || { cat "$work/tune_id.err"; fail "design tune --identified exited $?"; }
"$seactl" design tune --json > "$work/tune_file.json" || fail "design tune exited $?"
python3 - "$work/tune_id.json" "$work/tune_file.json" <<'PY' || fail "the identified gains"
import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:3])
print("identified: J_l %.4f, K_p,v %.3f; payload file: J_l %.4f, K_p,v %.3f" % (
    a["link_inertia_kg_m2"], a["gains"]["kp_v_nm_s_rad"], b["link_inertia_kg_m2"],
    b["gains"]["kp_v_nm_s_rad"]))
ok = "identified" in a["payload"] and abs(a["link_inertia_kg_m2"] / b["link_inertia_kg_m2"] - 1) < 0.01
ok = ok and abs(a["gains"]["kp_v_nm_s_rad"] / b["gains"]["kp_v_nm_s_rad"] - 1) < 0.01
sys.exit(0 if ok else 1)
PY
# An SRPAR's identification is refused, naming the field; so is a payload file beside it.
printf 'kind: seactl_identification\nrig: srpar\n' > "$work/srpar_id.yaml"
"$seactl" design tune --identified "$work/srpar_id.yaml" > "$work/e3.txt" 2>&1
[[ $? -eq 2 ]] && grep -q "rig" "$work/e3.txt" || { cat "$work/e3.txt"; fail "an SRPAR identification was not refused"; }
# A whole SRPAR identification, as `seactl identify` writes it: refused for its rig too (not
# for a key the rotary joint's file has not).
"$seactl" identify --config "$cfg/srpar/run_default.yaml" --out "$work/srpar_full.yaml" > /dev/null \
  || fail "the SRPAR identification"
"$seactl" design tune --identified "$work/srpar_full.yaml" > "$work/e5.txt" 2>&1
[[ $? -eq 2 ]] && grep -q "rig.*fourbythree_joint" "$work/e5.txt" \
  || { cat "$work/e5.txt"; fail "a whole SRPAR identification was not refused for its rig"; }
"$seactl" design tune --identified "$work/id.yaml" \
  --payload "$cfg/fourbythree/payloads/disk_1kg.yaml" > "$work/e4.txt" 2>&1
[[ $? -eq 2 ]] || { cat "$work/e4.txt"; fail "--payload beside --identified was not refused"; }
# A joint whose mounted payload is not the run file's (sim.payload: the 2 kg disk, J_l 0.924,
# where the file says the 0.5 kg disk, 0.740): identify reads the mounted one and says the file
# is off; design tune --identified then gives the 2 kg disk's gains.
sed -e "s#^joint: joint1.yaml#joint: $cfg/fourbythree/joint1.yaml#" \
    -e "s#^prescription: prescriptions/#prescription: $cfg/fourbythree/prescriptions/#" \
    -e "s#^  enabled: true#  enabled: false#" \
    -e "s#^  backlash: true#  backlash: true\n  payload: $cfg/fourbythree/payloads/disk_2kg.yaml#" \
    "$cfg/fourbythree/run_default.yaml" > "$work/run_2kg_mounted.yaml"
grep -q "^  payload: .*disk_2kg" "$work/run_2kg_mounted.yaml" || fail "run file"
"$seactl" identify --config "$work/run_2kg_mounted.yaml" --out "$work/id_2kg.yaml" \
  > "$work/out_2kg.txt" 2> "$work/err_2kg.txt" || { cat "$work/out_2kg.txt" "$work/err_2kg.txt"; fail "identify on the 2 kg disk"; }
grep "payload mounted" "$work/err_2kg.txt" || { cat "$work/err_2kg.txt"; fail "the wrong payload file was not said"; }
"$seactl" design tune --identified "$work/id_2kg.yaml" --json > "$work/tune_2kg.json" || fail "design tune"
"$seactl" design tune --payload "$cfg/fourbythree/payloads/disk_2kg.yaml" --json > "$work/tune_2kg_file.json" || fail "design tune"
python3 - "$work/tune_2kg.json" "$work/tune_2kg_file.json" <<'PY' || fail "the gains for the mounted payload"
import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:3])
print("mounted 2 kg, identified: J_l %.4f, K_p,v %.3f; the 2 kg disk's file: J_l %.4f, K_p,v %.3f" % (
    a["link_inertia_kg_m2"], a["gains"]["kp_v_nm_s_rad"], b["link_inertia_kg_m2"],
    b["gains"]["kp_v_nm_s_rad"]))
ok = abs(a["link_inertia_kg_m2"] / b["link_inertia_kg_m2"] - 1) < 0.01
ok = ok and abs(a["gains"]["kp_v_nm_s_rad"] / b["gains"]["kp_v_nm_s_rad"] - 1) < 0.01
sys.exit(0 if ok else 1)
PY
# A new payload, one command: identify payload writes the mounted 2 kg disk's payload file (the
# mass as weighed); a prescription carrying it makes a run that check-config reads and that
# verify passes, where the 0.5 kg disk's file fails it.
"$seactl" identify payload --config "$work/run_2kg_mounted.yaml" --mass 2 --name disk_2kg_measured \
  --out "$work/payload_measured.yaml" > "$work/out_p.txt" 2>&1 || { cat "$work/out_p.txt"; fail "identify payload exited $?"; }
cat "$work/out_p.txt"
head -1 "$work/payload_measured.yaml" | grep -q "^# seactl identify payload:" || fail "the payload file's marker"
python3 - "$work/payload_measured.yaml" <<'PY' || fail "the measured payload"
import re, sys
text = open(sys.argv[1]).read()
ai = float(re.search(r"^axis_inertia: ([-0-9.e+]+)", text, re.M).group(1))
print(f"axis_inertia {ai} (Table 11's 2 kg disk: 0.274)")
sys.exit(0 if abs(ai / 0.274 - 1) < 0.005 else 1)
PY
sed -e "s#^payload: .*#payload: $work/payload_measured.yaml#" -e "/^payload_schedule/d" \
    -e "/^  - {time: .*, payload:/d" \
    "$cfg/fourbythree/prescriptions/sec4_disk_change.yaml" > "$work/prescription_measured.yaml"
sed -e "s#^prescription: .*#prescription: $work/prescription_measured.yaml#" \
    "$work/run_2kg_mounted.yaml" > "$work/run_measured.yaml"
"$seactl" check-config --config "$work/run_measured.yaml" || fail "check-config on the measured payload"
"$seactl" verify --config "$work/run_2kg_mounted.yaml" > "$work/v_file.txt" 2>&1
[[ $? -eq 2 ]] || { cat "$work/v_file.txt"; fail "verify passed the 0.5 kg disk's file on the 2 kg disk"; }
"$seactl" verify --config "$work/run_measured.yaml" > "$work/v_measured.txt" 2>&1 \
  || { cat "$work/v_measured.txt"; fail "verify failed the measured payload's file"; }
grep "PASS" "$work/v_measured.txt"
# Refused: no --mass, an --out over the run's own file, and an SRPAR run.
"$seactl" identify payload --config "$work/run_2kg_mounted.yaml" > "$work/e6.txt" 2>&1
[[ $? -eq 2 ]] && grep -q -- "--mass" "$work/e6.txt" || { cat "$work/e6.txt"; fail "no --mass was not refused"; }
"$seactl" identify payload --config "$work/run_2kg_mounted.yaml" --mass 2 \
  --out "$work/payload_measured.yaml.not" > /dev/null 2>&1 || fail "a new --out path was refused"
"$seactl" identify payload --config "$work/run_2kg_mounted.yaml" --mass 2 \
  --out "$cfg/fourbythree/payloads/disk_2kg.yaml" > "$work/e7.txt" 2>&1
[[ $? -eq 2 ]] || { cat "$work/e7.txt"; fail "an --out over a payload file it did not write was not refused"; }
"$seactl" identify payload --config "$cfg/srpar/run_default.yaml" --mass 2 > "$work/e8.txt" 2>&1
[[ $? -eq 2 ]] && grep -q "rotary joint" "$work/e8.txt" || { cat "$work/e8.txt"; fail "an SRPAR run was not refused"; }
echo "identify_rotary: PASS"
