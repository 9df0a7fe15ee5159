#!/usr/bin/env bash
# Puts maxon's own device descriptions (EDS/DCF, INI format) of the drives seactl supports into
# DEST under fixed names, for the tests that run an independent drive with the vendor's object
# dictionary (test/epos/strict_drive.sh) and for `check-config` against a real dictionary:
#
#   epos4_50_15_fw0170.dcf  EPOS4 Module 50/15, firmware 0x0170 (maxon's DCF, EPOS4 Device
#                           Driver 3.7.1.0, 2021-09-14; shipped in maxon's maxon_epos4_ros1)
#   epos4_50_5_fw0150.eds   EPOS4 Module 50/5, firmware 0x0150 (maxon's EDS, 2018-12-13)
#   epos2_70_10_fw2122.eds  EPOS2 70/10, firmware 0x2122 (maxon's EDS, 2011-03-02)
#
# maxon does not publish these files for download (EPOS Studio exports them from a connected
# drive), and this repository does not carry them: they are maxon's. They are looked for, in
# this order, in
#   1. $SEACTL_DEVICE_DESCRIPTIONS (a folder holding the three names above),
#   2. ../shared/device_descriptions beside the repository,
#   3. the workplace's snapshots of the public repositories that ship them
#      (/work/.mirror/Roboprotos+maxon_epos4_ros1, /work/.mirror/Pejman712+CRF).
# A lab with its own drive exports its DCF from EPOS Studio and sets epos.device_description.
#
# usage: device_descriptions.sh DEST     exit 0: all three in DEST; 1: names what is missing
set -euo pipefail
dest=${1:?usage: device_descriptions.sh DEST}
root=$(cd "$(dirname "$0")/.." && pwd)
mkdir -p "$dest"
mirror=${SEACTL_MIRROR:-/work/.mirror}

# name | snapshot | path in the snapshot
sources=(
  "epos4_50_15_fw0170.dcf|Roboprotos+maxon_epos4_ros1|maxon_epos4_ros_canopen/config/epos4_50_15_can_ec90flat_gp52c_mile800_node1.dcf"
  "epos4_50_5_fw0150.eds|Pejman712+CRF|modules/Devices/CANopenDrivers/config/MaxonEPOS4/MaxonEPOS4.eds"
  "epos2_70_10_fw2122.eds|Pejman712+CRF|modules/Devices/CANopenDrivers/config/MaxonEPOS2/MaxonEPOS2.eds"
)
missing=()
for s in "${sources[@]}"; do
  IFS='|' read -r name repo path <<<"$s"
  found=""
  for dir in "${SEACTL_DEVICE_DESCRIPTIONS:-}" "$root/../shared/device_descriptions"; do
    if [[ -n "$dir" && -f "$dir/$name" ]]; then
      cp "$dir/$name" "$dest/$name"
      found="$dir/$name"
      break
    fi
  done
  if [[ -z "$found" && -d "$mirror/$repo/repo" ]]; then
    if git --git-dir="$mirror/$repo/repo" show "HEAD:$path" >"$dest/$name.part" 2>/dev/null; then
      mv "$dest/$name.part" "$dest/$name"
      found="$repo:$path"
    fi
    rm -f "$dest/$name.part"
  fi
  # The file must be maxon's: its [DeviceInfo] names the vendor number 0xFB.
  if [[ -n "$found" ]] && ! grep -qi '^VendorNumber=0x000000FB' "$dest/$name"; then
    echo "device_descriptions: $found is not a maxon device description (no VendorNumber=0x000000FB)" >&2
    rm -f "$dest/$name"
    found=""
  fi
  if [[ -n "$found" ]]; then
    echo "device_descriptions: $name <- $found"
  else
    missing+=("$name")
  fi
done
if ((${#missing[@]})); then
  echo "device_descriptions: not found: ${missing[*]} (set SEACTL_DEVICE_DESCRIPTIONS to a folder holding them)" >&2
  exit 1
fi
