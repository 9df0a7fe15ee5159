# Sourced by the SRPAR identification tests, with their arguments SEACTL REPO: sets seactl,
# repo, cfg, a work directory removed at exit, fail() and make_run().
set -u
seactl=$(realpath "$1")
repo=$(realpath "$2")
cfg=$repo/config/srpar
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

# A run: run_default on the simulated clock, no telemetry, its files by absolute path.
# $1: lines after its `platform:` ("\nidentification: FILE" or ""), $2: the patient file,
# $3: the gain table, $4: lines after the sim section's `seed: 1` (the simulated plant).
make_run() {
  sed -e "s#^platform: platform.yaml#platform: $cfg/platform.yaml$1#" \
      -e "s#^patient: patients/table1_subject.yaml#patient: $2#" \
      -e "s#^prescription: prescriptions/#prescription: $cfg/prescriptions/#" \
      -e "s#simulated_patient: simulated/#simulated_patient: $cfg/simulated/#" \
      -e "s#design: design_rrdmjls_rig.yaml#design: $cfg/design_rrdmjls_rig.yaml#" \
      -e "s#gains: gains_rrdmjls_rig.yaml#gains: $3#" \
      -e "s#clock: realtime #clock: simulated#" \
      -e "s#^  enabled: true#  enabled: false#" \
      -e "s#^  seed: 1#  seed: 1$4#" \
      "$cfg/run_default.yaml"
}
