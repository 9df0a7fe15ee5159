#!/usr/bin/env bash
# No output of seactl ever replaces one of its inputs (issue 22): a telemetry log or a --out is
# compared with every file the command reads by device and inode (a hard link, a symbolic
# link, another spelling of the path are the same file), refused with exit 2 and a message
# naming both, and the input is left as it was. On a private copy of config/.
set -u
seactl=$(realpath "$1")
config_dir=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp -r "$config_dir" "$work/config"
cp -r "$config_dir" "$work/pristine"
cd "$work" || exit 1
fail=0
# expect EXIT "MESSAGE FRAGMENT" ARGS...: the exit code and a fragment of stdout + stderr.
expect() {
  local want=$1 msg=$2
  shift 2
  local out rc
  out=$("$seactl" "$@" 2>&1)
  rc=$?
  if [[ $rc -ne $want ]]; then
    echo "FAIL (exit $rc, expected $want): seactl $*"; echo "  ${out:0:600}"; fail=1; return
  fi
  if [[ "$out" != *"$msg"* ]]; then
    echo "FAIL (message): seactl $*"; echo "  got: ${out:0:600}"; echo "  expected: $msg"
    fail=1; return
  fi
  echo "ok (exit $rc): seactl $* -> $(grep -m1 -F -- "$msg" <<<"$out")"
}
# intact FILE...: each file of the copy is as shipped.
intact() {
  local f
  for f in "$@"; do
    if ! cmp -s "config/$f" "pristine/$f"; then
      echo "FAIL: config/$f was changed"; fail=1
      cp "pristine/$f" "config/$f"
    fi
  done
}
set_url() {  # RUN_FILE URL: the run file's telemetry log, enabled
  python3 - "$1" "$2" <<'PY'
import re, sys
p, url = sys.argv[1], sys.argv[2]
s = open(p).read()
s = re.sub(r'(?m)^  url: .*$', '  url: "' + url + '"', s, count=1)
s = re.sub(r'(?m)^  enabled: false', '  enabled: true', s, count=1)
open(p, "w").write(s)
PY
}

# 1. The telemetry log. A hard link to the platform: the run overwrote platform.yaml.
ln config/srpar/platform.yaml p.lcmlog
cp config/srpar/run_open_loop.yaml run_link.yaml
sed -i 's|^platform: .*|platform: config/srpar/platform.yaml|; s|^patient: .*|patient: config/srpar/patients/table1_subject.yaml|; s|^prescription: .*|prescription: config/srpar/prescriptions/table1_subject.yaml|; s|^  simulated_patient: [^ ]*|  simulated_patient: config/srpar/simulated/table1_subject.yaml|' run_link.yaml
set_url run_link.yaml "file://p.lcmlog?mode=w"
for cmd in check-config run; do
  expect 2 "'file://p.lcmlog?mode=w' would overwrite config/srpar/platform.yaml" \
    $cmd --config run_link.yaml
done
intact srpar/platform.yaml
# The filter's source, which the runtime reads for its hash (the URL's path is relative to the
# run file that names it, as every path there).
set_url config/srpar/run_hinf_rig.yaml "file://hinf_rig.yaml?mode=w"
for cmd in check-config run; do
  expect 2 "'file://hinf_rig.yaml?mode=w' would overwrite config/srpar/hinf_rig.yaml" \
    $cmd --config config/srpar/run_hinf_rig.yaml
done
intact srpar/hinf_rig.yaml
cp pristine/srpar/run_hinf_rig.yaml config/srpar/run_hinf_rig.yaml
# A symbolic link to the URDF.
ln -s config/urdf/srpar.urdf urdf.lcmlog
set_url run_link.yaml "file://urdf.lcmlog?mode=w"
expect 2 "would overwrite config/urdf/srpar.urdf" check-config --config run_link.yaml
intact urdf/srpar.urdf
# check-config --json lists what the run reads.
expect 0 '"inputs":["config/srpar/run_hinf_rig.yaml",' check-config --config config/srpar/run_hinf_rig.yaml --json

# 2. design --out: never onto a file the design read, however it is named.
design=config/srpar/design_rrdmjls_rig.yaml
ln -s srpar/platform.yaml config/platform_link.yaml
ln config/srpar/patients/table1_subject.yaml patient_hard.yaml
for out in config/srpar/platform.yaml "$design" config/platform_link.yaml patient_hard.yaml \
  "$work/config/srpar/../srpar/platform.yaml"; do
  expect 2 "cannot write $out (--out): it is config/srpar/" design rrdmjls --config "$design" --out "$out"
done
# The platform's URDF (the design's platform names it).
expect 2 "cannot write config/urdf/srpar.urdf (--out): it is config/urdf/srpar.urdf, an input" \
  design rrdmjls --config "$design" --out config/urdf/srpar.urdf
# Not an input, but no gain table either: a run file, a filter.
for out in config/srpar/run_default.yaml config/srpar/hinf_rig_1khz.yaml; do
  expect 2 "cannot write $out (--out): it exists and is not an RR-DMJLS gain table" \
    design rrdmjls --config "$design" --out "$out"
done
intact srpar/platform.yaml srpar/design_rrdmjls_rig.yaml srpar/patients/table1_subject.yaml \
  urdf/srpar.urdf srpar/run_default.yaml srpar/hinf_rig_1khz.yaml
# design hinf: its source, a run file, a gain table.
expect 2 "cannot write config/srpar/hinf_paper.yaml (--out): it is config/srpar/hinf_paper.yaml, an input" \
  design hinf --c2d --config config/srpar/hinf_paper.yaml --out config/srpar/hinf_paper.yaml
for out in config/srpar/run_hinf.yaml config/srpar/gains_rrdmjls.yaml; do
  expect 2 "cannot write $out (--out): it exists and is not a discrete filter" \
    design hinf --c2d --config config/srpar/hinf_paper.yaml --out "$out"
done
intact srpar/hinf_paper.yaml srpar/run_hinf.yaml srpar/gains_rrdmjls.yaml
# An earlier output of the same kind is replaced whole, through a symbolic link to it too, and
# no temporary file is left behind.
ln -s hinf_paper_1khz.yaml config/srpar/filter_link.yaml
expect 0 "wrote config/srpar/filter_link.yaml" \
  design hinf --c2d --config config/srpar/hinf_paper.yaml --out config/srpar/filter_link.yaml
[[ -L config/srpar/filter_link.yaml ]] || { echo "FAIL: the symbolic link was replaced"; fail=1; }
intact srpar/hinf_paper_1khz.yaml
expect 0 "wrote config/srpar/gains_rrdmjls_rig.yaml" \
  design rrdmjls --config "$design" --out config/srpar/gains_rrdmjls_rig.yaml
intact srpar/gains_rrdmjls_rig.yaml
if ls -a config/srpar | grep -q seactl-; then
  echo "FAIL: a temporary file was left: $(ls -a config/srpar | grep seactl-)"; fail=1
fi

# 3. A controller whose coefficients overflow: named at load, no hang, nothing written.
cp config/srpar/hinf_paper_1khz.yaml filter_before.yaml
sed 's|334000000000.0|1e308|' config/srpar/hinf_paper.yaml >hinf_huge.yaml
expect 2 "key 'continuous.den[2]': expected a finite number in [-1e+60, 1e+60], got '1e308'" \
  design hinf --c2d --config hinf_huge.yaml --out config/srpar/hinf_paper_1khz.yaml
sed 's|den: \[1.0, 0.0003141592653575842\]|den: [1.0, 1e308]|' config/srpar/hinf_synthesized.yaml >hinf_big.yaml
expect 2 "got '1e308'" design hinf --c2d --config hinf_big.yaml --out config/srpar/hinf_paper_1khz.yaml
# In range, but a pole at -1e40 rad/s: the discretization cannot match its controller.
sed 's|den: \[1.0, 0.0003141592653575842\]|den: [1.0, 1e40]|' config/srpar/hinf_synthesized.yaml >hinf_fast.yaml
expect 2 "no filter written" design hinf --c2d --config hinf_fast.yaml --out config/srpar/hinf_paper_1khz.yaml
cmp -s filter_before.yaml config/srpar/hinf_paper_1khz.yaml || { echo "FAIL: the filter was replaced"; fail=1; }
expect 2 '"ok":false' design hinf --c2d --config hinf_fast.yaml --json

# 4. --out where a command writes nothing is refused; where it does, it writes.
expect 2 "--out is not an option of 'run'" run --config config/srpar/run_open_loop.yaml --out o.yaml
expect 2 "--out is not an option of 'check-config'" check-config --config config/srpar/run_open_loop.yaml --out o.yaml
expect 2 "--out is not an option of 'experiment force-steps'" experiment force-steps --controller rrdmjls --mode passive --out o.yaml
expect 2 "--out is not an option of 'design rrdmjls --sweep'" design rrdmjls --config "$design" --sweep --out o.yaml
[[ -e o.yaml ]] && { echo "FAIL: o.yaml written"; fail=1; }
expect 0 "wrote tune.json" design tune --config config/fourbythree/run_default.yaml --out tune.json
python3 -c 'import json,sys; d=json.load(open("tune.json")); assert d["design"]=="tune" and d["gains"]["kp_v_nm_s_rad"]>0' ||
  { echo "FAIL: tune.json"; fail=1; }
expect 0 '"design":"tune"' design tune --out tune.json --json
expect 2 "cannot write config/fourbythree/run_default.yaml (--out): it is config/fourbythree/run_default.yaml" \
  design tune --config config/fourbythree/run_default.yaml --out config/fourbythree/run_default.yaml
expect 0 "wrote nyquist.json" experiment nyquist --points 50 --out nyquist.json
python3 -c 'import json; d=json.load(open("nyquist.json")); assert d["experiment"]=="nyquist" and len(d["inner"][0]["w"])==50' ||
  { echo "FAIL: nyquist.json"; fail=1; }
expect 2 "it exists and is not Nyquist curves" experiment nyquist --out tune.json
intact fourbythree/run_default.yaml

# Every file check-config opens under the copy is in its input list (strace, where there is one).
if command -v strace >/dev/null && strace -f -o /dev/null true 2>/dev/null; then
  for run in srpar/run_default.yaml srpar/run_hinf_rig.yaml srpar/run_epos_virtual.yaml \
    fourbythree/run_default.yaml; do
    strace -f -e trace=open,openat -o trace.txt "$seactl" check-config --config "config/$run" --json >listed.json 2>/dev/null
    python3 - "$work" trace.txt listed.json "$run" <<'PY' || fail=1
import json, os, re, sys
work, trace, listed, run = sys.argv[1:]
inputs = {os.path.realpath(os.path.join(work, p)) for p in json.load(open(listed))["inputs"]}
opened = set()
for line in open(trace):
    m = re.search(r'open(?:at)?\((?:AT_FDCWD, )?"([^"]+)"', line)
    if m and "ENOENT" not in line:
        p = os.path.realpath(os.path.join(work, m.group(1)))
        if p.startswith(os.path.join(work, "config") + os.sep) and os.path.isfile(p):
            opened.add(p)
missing = sorted(opened - inputs)
if missing:
    print(f"FAIL: check-config {run} reads files missing from its input list: {missing}")
    sys.exit(1)
print(f"ok: check-config {run}: all {len(opened)} files it opens are in its input list")
PY
  done
else
  echo "(no strace here: the input list's completeness is not traced)"
fi
exit $fail
