"""A strict maxon EPOS for the test suite: python-canopen's LocalNode whose object dictionary is
maxon's own device description (EDS/DCF, `canopen.import_od`), in front of a plant written here
from the physics of the run file's rig. Independent of seactl's virtual drive and simulator: it
shares with them only the run files (parameters) and the CANopen/CiA 402 standards.

usage: strict_epos.py DESCRIPTION HUB_SOCKET NODE_ID RUN_YAML [options]
  DESCRIPTION  maxon's EDS/DCF (tools/device_descriptions.sh puts them into a work folder;
               never into the repository)
  HUB_SOCKET   the `seactl canhub` socket (struct can_frame over AF_UNIX SOCK_SEQPACKET)
  RUN_YAML     the run file the master uses (rig: srpar or fourbythree_joint, and the files it
               references: platform/joint yaml, patient, payload, URDF)
options: --timeout S, --initial-state STATE, --initial-fault-code CODE, --initial-mode MODE,
  --set INDEX[:SUB]=VALUE (as EPOS Studio would have stored it), --no-motor-data,
  --rated-torque-unit uNm|mNm (0x6076: the EPOS4's uN m by default),
  --patient-mode fixed|resistive|passive, --status-file PATH (the summary, rewritten on every
  NMT command, within 50 ms of an abort, EMCY or NMT change, else every 0.5 s), --quiet
It exits on SIGTERM/SIGINT or after --timeout, printing the SDO/abort/EMCY log on stderr and
a JSON summary on stdout.

What it is strict about (each a named SDO abort, recorded with the object and the code):
  - an object the file lacks: 0x06020000; a sub-index it lacks: 0x06090011 (python-canopen)
  - a write of the wrong size: 0x06070010 (python-canopen)
  - a write to ro/const: 0x06010002, a read of wo: 0x06010001 (python-canopen)
  - a write outside the file's [LowLimit, HighLimit]: 0x06090031 (too high) / 0x06090032 (too
    low) (here, in a write callback)
  - values the object's meaning excludes: 0x06090030 (a mode 0x6502 does not list, a homing
    method 0x60E3 does not list, a reserved transmission type, a COB-ID changed while the PDO
    is valid or in a reserved range, a non-zero 0x1003:00), 0x06040043 (two consumer entries
    for one node), 0x08000020 (a wrong save/restore signature)
  - PDO mapping (CiA 301; the abort codes as CANopenNode uses them): an entry written while the
    PDO is valid or its count is not 0: 0x06010000; an object that does not exist, is not
    PDO-mappable in the file, is not writable (RPDO) / readable (TPDO) or whose length is not
    the entry's: 0x06040041; more than 64 bits: 0x06040042.
The standards behind the rest: CiA 301 (NMT with boot-up, heartbeat producer 0x1017, consumer
0x1016 with the communication-error behaviour 0x1029, EMCY with 0x1001/0x1003, SYNC, PDOs:
RPDO types 0-240 applied at the next SYNC, 254/255 at once; TPDO types 1-240 every n-th SYNC, 0
on SYNC after a change, 254/255 on change) and CiA 402-2 (IEC 61800-7-201: the drive state
machine with all its transitions, the statusword, quick stop 0x605A, fault reaction 0x605E,
disable operation 0x605C, shutdown 0x605B, abort connection 0x6007; modes pv 3, hm 6, csv 9, cst
10).

The clock: one plant step of the platform's sample time per SYNC (the master runs in lock-step
on a simulated clock in these tests). Without SYNC for 20 ms the drive's clock follows the wall
clock from its last SYNC, so that its timers (heartbeat producer, consumer) go on when the
master stalls or dies; the plant moves on that clock when the power stage is off (a coasting
motor, a spring relaxing between runs), while a stop ramp runs, or once the master is declared
lost, but not while the drive is powered for a live master's commands, so that a master paused
on a loaded machine does not shift the plant against its commands.
"""
import argparse
import json
import logging
import math
import os
import random
import signal
import struct
import sys
import time
import xml.etree.ElementTree as ET

import canopen
import yaml
from canopen.objectdictionary import ODVariable, datatypes as dt
from canopen.sdo import SdoAbortedError

from unix_hub_bus import UnixHubBus

logging.getLogger("canopen").setLevel(logging.ERROR)

TWO_PI = 2.0 * math.pi
RPM = TWO_PI / 60.0  # rad/s per rpm

ABORT_NAMES = {
    0x05030000: "toggle bit not alternated",
    0x05040001: "command specifier not valid",
    0x06010000: "unsupported access to an object",
    0x06010001: "attempt to read a write-only object",
    0x06010002: "attempt to write a read-only object",
    0x06020000: "object does not exist in the object dictionary",
    0x06040041: "object cannot be mapped to the PDO",
    0x06040042: "number and length of the objects to be mapped would exceed the PDO length",
    0x06040043: "general parameter incompatibility",
    0x06070010: "data type does not match, length of service parameter does not match",
    0x06090011: "sub-index does not exist",
    0x06090030: "invalid value for parameter",
    0x06090031: "value of parameter written too high",
    0x06090032: "value of parameter written too low",
    0x060A0023: "resource not available",
    0x08000000: "general error",
    0x08000020: "data cannot be transferred or stored to the application",
    0x08000022: "data cannot be transferred because of the present device state",
}

EMCY_NAMES = {
    0x0000: "error reset / no error",
    0x8130: "life guard error or heartbeat error",
    0x8210: "PDO not processed due to length error",
    0x8220: "PDO length exceeded",
    0x8611: "following error",
}

# CiA 402 states and the statusword bits 0-3, 5, 6 of each (bit 4 "voltage enabled" is the power
# stage, bit 9 "remote" is set, the mode-specific bits 10, 12, 13 are added by the mode).
NRTSO, SOD, RTSO, SO, OE, QSA, FRA, FAULT = (
    "not ready to switch on", "switch on disabled", "ready to switch on", "switched on",
    "operation enabled", "quick stop active", "fault reaction active", "fault")
STATE_BITS = {NRTSO: 0x0000, SOD: 0x0040, RTSO: 0x0021, SO: 0x0023, OE: 0x0027, QSA: 0x0007,
              FRA: 0x000F, FAULT: 0x0008}
INITIAL_STATES = {"switch-on-disabled": SOD, "ready-to-switch-on": RTSO, "switched-on": SO,
                  "operation-enabled": OE, "quick-stop-active": QSA, "fault": FAULT}

NMT_CODES = {"INITIALISING": 0x00, "STOPPED": 0x04, "OPERATIONAL": 0x05, "PRE-OPERATIONAL": 0x7F}
MODE_NAMES = {1: "pp", 3: "pv", 4: "tq", 6: "hm", 7: "ip", 8: "csp", 9: "csv", 10: "cst"}
# 0x6502 bit per mode (CiA 402-2)
MODE_BIT = {1: 0, 2: 1, 3: 2, 4: 3, 6: 5, 7: 6, 8: 7, 9: 8, 10: 9}


def hex4(v):
    return f"0x{v:04X}"


def hex8(v):
    return f"0x{v:08X}"


def objname(index, sub):
    return f"0x{index:04X}:{sub:02X}"


def percentile(values, p):
    if not values:
        return None
    s = sorted(values)
    k = (len(s) - 1) * p / 100.0
    lo, hi = int(math.floor(k)), int(math.ceil(k))
    return s[lo] + (s[hi] - s[lo]) * (k - lo)


# ---------------------------------------------------------------------------------------------
# The run file: the rig's physical parameters
# ---------------------------------------------------------------------------------------------

def load_yaml(path):
    with open(path) as f:
        return yaml.safe_load(f)


def urdf_axis_inertia(path, link_name, joint_name):
    """The link's inertia about its joint's axis, from the URDF (I about the link origin, taken
    as on the axis, as the project's URDFs state)."""
    root = ET.parse(path).getroot()
    axis = [0.0, 0.0, 1.0]
    for j in root.findall("joint"):
        if j.get("name") == joint_name and j.find("axis") is not None:
            axis = [float(x) for x in j.find("axis").get("xyz").split()]
    n = math.sqrt(sum(a * a for a in axis))
    axis = [a / n for a in axis]
    for link in root.findall("link"):
        if link.get("name") == link_name:
            i = link.find("inertial/inertia")
            m = [[float(i.get("ixx")), float(i.get("ixy", 0)), float(i.get("ixz", 0))],
                 [float(i.get("ixy", 0)), float(i.get("iyy")), float(i.get("iyz", 0))],
                 [float(i.get("ixz", 0)), float(i.get("iyz", 0)), float(i.get("izz"))]]
            return sum(axis[r] * m[r][c] * axis[c] for r in range(3) for c in range(3))
    raise ValueError(f"{path}: no link '{link_name}'")


class SrparPlant:
    """The SRPAR: motor -> belt (N_p) -> ballscrew (lead l, rho = 2 pi / l) -> nut -> spring K_s ->
    ankle lever J (m/rad) -> foot plate + the patient's ankle (inertia, damping, stiffness). In
    motor coordinates: the nut is at x = phi_m / (rho N_p), the spring deflection is
    d = x - J phi_l and its force F_s = K_s d (compression positive); the motor sees F_s / (rho N_p).
      J_eq w_m' = K_t i - C_eq w_m - F_s / (rho N_p)
      (J_plat + J_h) phi_l'' = J F_s - (C_plat + C_h) phi_l' - K_h phi_l
    The EPOS's velocity loop is a PI on the motor velocity (the platform's rig_loops gains) whose
    current is limited to drive.current_limit; its current loop is taken as ideal. Sensors: the
    motor encoder (counts_per_rev, quadrature counter), the spring potentiometer through its log
    taper V = V_s (b^u - 1) / (b - 1), u = 1/2 + d / travel, on an adc_bits ADC, velocity actual
    from the counts differenced per sample through the drive's velocity filter."""

    kind = "srpar"

    def __init__(self, run, run_dir, patient_mode, rng):
        plat_path = os.path.join(run_dir, run["platform"])
        p = load_yaml(plat_path)
        pat = load_yaml(os.path.join(run_dir, run["patient"]))
        sim = run.get("sim") or {}
        tr, mo = p["transmission"], p["motor"]
        self.ts = float(p["sample_time"])
        self.substeps = int(sim.get("substeps", 10))
        self.np_ = float(tr["pulley_ratio"])
        self.rho = TWO_PI / float(tr["screw_lead"])
        self.a = self.rho * self.np_  # rad of motor per m of nut
        self.jac = float(tr["jacobian"])
        screw_inertia = float(tr.get("pulley_inertia", 0.0)) + float(tr.get("nut_mass", 0.0)) / self.rho ** 2
        screw_damping = float(tr.get("pulley_damping", 0.0)) + float(tr.get("nut_damping", 0.0)) / self.rho ** 2
        self.j_eq = float(mo["inertia"]) + screw_inertia / self.np_ ** 2
        self.c_eq = float(mo["damping"]) + screw_damping / self.np_ ** 2
        self.kt = float(mo["torque_constant"])
        self.rated_current = float(mo.get("winding", {}).get("rated_current", 0.0))
        self.ks = float(p["spring"]["stiffness"])
        ankle = pat["modes"][patient_mode]
        self.patient_mode = patient_mode
        self.j_l = float(p["platform"]["inertia"]) + float(ankle["inertia"])
        self.c_l = float(p["platform"]["damping"]) + float(ankle["damping"])
        self.k_l = float(ankle["stiffness"])
        drv = p["drive"]
        self.i_max = float(drv["current_limit"])
        self.max_speed = float(drv["max_speed"])
        self.quick_stop_deceleration = float(drv.get("quick_stop_deceleration", 0.0))
        loops = drv.get("rig_loops") or {}
        # The velocity PI [A/(rad/s)], [A/rad]; without rig_loops a loop of 60 Hz crossover.
        wv = TWO_PI * 60.0
        self.kp = float(loops.get("velocity_kp", wv * self.j_eq / self.kt))
        self.ki = float(loops.get("velocity_ki", self.kp * wv / 4.0))
        fv = float(loops.get("velocity_filter", 0.0))
        self.vel_alpha = 1.0 - math.exp(-TWO_PI * fv * self.ts) if fv > 0 else 1.0
        sens = p["sensors"]
        self.cpr = int(sens["motor_encoder"]["counts_per_rev"])
        pot = sens["spring_potentiometer"]
        self.vs = float(pot["supply_voltage"])
        self.travel = float(pot["travel"])
        self.taper = float(pot["taper_base"])
        self.adc_levels = 2 ** int(pot.get("adc_bits", 12))
        sens_sim = sim.get("sensors") or {}
        self.quantize = bool(sens_sim.get("quantize", True))
        self.noise = float(sens_sim.get("potentiometer_noise", 0.0))
        self.rng = rng
        # State: at rest, ankle at neutral, spring relaxed, the counter at 0.
        self.phi_m = self.w_m = self.phi_l = self.w_l = 0.0
        self.z = 0.0  # velocity-loop integrator [rad]
        self.current = 0.0
        self.limited = False
        self.count_offset = 0  # set by homing: position actual = counts + offset
        self.prev_counts = self.counts()
        self.vel_meas = 0.0
        self.max_abs_force = 0.0

    # --- sensors
    def counts(self):
        return math.floor(self.phi_m * self.cpr / TWO_PI) if self.quantize else round(self.phi_m * self.cpr / TWO_PI)

    def spring_deflection(self):
        return self.phi_m / self.a - self.jac * self.phi_l

    def spring_force(self):
        return self.ks * self.spring_deflection()

    def pot_millivolts(self):
        u = 0.5 + self.spring_deflection() / self.travel
        v = self.vs * math.expm1(u * math.log(self.taper)) / (self.taper - 1.0)
        if self.noise > 0:
            v += self.rng.gauss(0.0, self.noise)
        v = min(max(v, 0.0), self.vs)
        if self.quantize:
            code = min(int(v / self.vs * self.adc_levels), self.adc_levels - 1)
            v = (code + 0.5) * self.vs / self.adc_levels
        return int(round(v * 1000.0))

    def torque_per_amp(self):
        return self.kt

    # --- one sample
    def step(self, demand, value):
        """demand: None (power stage off), 'velocity' (value: motor rad/s), 'torque' (value: N m
        at the motor shaft), 'brake' (the current limit against the motion)."""
        h = self.ts / self.substeps
        self.limited = False
        if demand != "velocity":
            self.z = 0.0
        for _ in range(self.substeps):
            f_s = self.ks * (self.phi_m / self.a - self.jac * self.phi_l)
            if demand is None:
                i = 0.0
            elif demand == "velocity":
                e = value - self.w_m
                i = self.kp * e + self.ki * self.z
                if abs(i) > self.i_max:
                    i = math.copysign(self.i_max, i)
                    self.limited = True
                    # conditional integration: no wind-up while saturated further out
                    if e * i < 0:
                        self.z += e * h
                else:
                    self.z += e * h
            elif demand == "torque":
                i = value / self.kt
                if abs(i) > self.i_max:
                    i = math.copysign(self.i_max, i)
                    self.limited = True
            else:  # brake at the current limit
                i = -math.copysign(self.i_max, self.w_m) if abs(self.w_m) > 1e-9 else 0.0
                self.limited = True
            self.current = i
            self.w_m += h * (self.kt * i - self.c_eq * self.w_m - f_s / self.a) / self.j_eq
            self.phi_m += h * self.w_m
            # the ankle's damping implicitly (its C_h / J is stiff in the fixed mode)
            self.w_l = (self.w_l + h * (self.jac * f_s - self.k_l * self.phi_l) / self.j_l) / (1.0 + h * self.c_l / self.j_l)
            self.phi_l += h * self.w_l
        self.max_abs_force = max(self.max_abs_force, abs(self.spring_force()))
        c = self.counts()
        raw = (c - self.prev_counts) * TWO_PI / self.cpr / self.ts
        self.prev_counts = c
        self.vel_meas += self.vel_alpha * (raw - self.vel_meas)

    def velocity(self):
        return self.vel_meas

    def true_velocity(self):
        return self.w_m

    def report(self):
        return {"plant": "srpar", "patient_mode": self.patient_mode,
                "ankle_angle_rad": round(self.phi_l, 6), "ankle_velocity_rad_s": round(self.w_l, 6),
                "spring_force_n": round(self.spring_force(), 3), "max_abs_spring_force_n": round(self.max_abs_force, 3),
                "motor_angle_rad": round(self.phi_m, 6), "motor_velocity_rad_s": round(self.w_m, 6)}


class RotaryPlant:
    """The rotary SEA joint (FourByThree joint 1): theta (motor + harmonic drive, reflected to the
    output) driven by the drive's torque, a spring (k, h) with backlash, the link (URDF inertia +
    payload):
      J_m theta'' = tau - f_m theta' - C_m sgn(theta') - tau_s
      J_l q''     = tau_s,   tau_s = k e + h e',  e = dead-zone(theta - q, backlash / 2)
    Coulomb friction with sticking (the motor stays at rest while |tau - tau_s| <= C_m). The
    drive's main sensor (0x6064, 0x606C) is the encoder on theta, sensor 2 (0x60E4:02) the link
    encoder on q. The payload schedule of the run file is mounted at its time, counted from the
    first SYNC in operation enabled."""

    kind = "rotary"

    def __init__(self, run, run_dir):
        jpath = os.path.join(run_dir, run["joint"])
        j = load_yaml(jpath)
        jdir = os.path.dirname(jpath)
        sim = run.get("sim") or {}
        self.ts = float(j["sample_time"])
        self.substeps = int(sim.get("substeps", 10))
        self.j_m = float(j["motor"]["inertia"])
        self.f_m = float(j["motor"]["viscous_friction"])
        self.c_m = float(j["motor"]["coulomb_friction"]) if sim.get("coulomb_friction", True) else 0.0
        self.k = float(j["spring"]["stiffness"])
        self.h = float(j["spring"]["damping"])
        self.backlash = float(j.get("backlash", 0.0)) if sim.get("backlash", True) else 0.0
        d = j["drive"]
        self.gear = float(d["gear_ratio"])
        self.motor_rated_torque = float(d["motor_rated_torque"])
        self.motor_kt = float(d["motor_torque_constant"])
        self.max_torque = float(d["max_torque"])
        self.cpr = int(j["sensors"]["motor_encoder"]["counts_per_rev"])
        self.link_cpr = int(j["sensors"]["link_encoder"]["counts_per_rev"])
        u = j["urdf"]
        self.j_link = urdf_axis_inertia(os.path.join(jdir, u["file"]), u["link"], u["joint"])
        # The task's prescription names the payloads: the one at the start and the changes it
        # plans (paths relative to the prescription file).
        rx_path = os.path.join(run_dir, run["prescription"])
        rx = load_yaml(rx_path)
        rx_dir = os.path.dirname(rx_path)
        self.payload = load_yaml(os.path.join(rx_dir, rx["payload"]))
        self.j_l = self.j_link + float(self.payload.get("axis_inertia", 0.0))
        sched = rx.get("payload_schedule") or []
        self.schedule = sorted((float(e["time"]), float(load_yaml(os.path.join(rx_dir, e["payload"])).get("axis_inertia", 0.0)))
                               for e in sched)
        self.quantize = bool((sim.get("sensors") or {}).get("quantize", True))
        self.theta = self.w = self.q = self.wq = 0.0
        self.tau = 0.0
        self.limited = False
        self.count_offset = 0
        self.prev_counts = self.counts()
        self.vel_meas = 0.0
        self.t_enabled = None
        self.payload_changes = []
        self.max_abs_spring_torque = 0.0

    def counts(self):
        v = self.theta * self.cpr / TWO_PI
        return math.floor(v) if self.quantize else round(v)

    def link_counts(self):
        v = self.q * self.link_cpr / TWO_PI
        return math.floor(v) if self.quantize else round(v)

    def spring_torque(self):
        e = self.theta - self.q
        half = self.backlash / 2.0
        if abs(e) <= half:
            return 0.0
        e -= math.copysign(half, e)
        return self.k * e + self.h * (self.w - self.wq)

    def torque_per_amp(self):
        return self.gear * self.motor_kt

    def mount_payloads(self, t):
        while self.schedule and t + 1e-12 >= self.schedule[0][0]:
            at, extra = self.schedule.pop(0)
            self.j_l = self.j_link + extra
            self.payload_changes.append({"time_s": at, "link_inertia": round(self.j_l, 6)})

    def step(self, demand, value):
        """demand: None (no torque), 'torque' (value: N m at theta), 'velocity' (a velocity loop of
        the drive: not configured for this joint, taken as 20 Hz on J_m), 'brake' (the torque limit
        against the motion)."""
        h = self.ts / self.substeps
        self.limited = False
        for _ in range(self.substeps):
            if demand is None:
                tau = 0.0
            elif demand == "torque":
                tau = value
            elif demand == "velocity":
                tau = TWO_PI * 20.0 * self.j_m * (value - self.w)
            else:
                tau = -math.copysign(self.max_torque, self.w) if abs(self.w) > 1e-9 else 0.0
            if abs(tau) > self.max_torque:
                tau = math.copysign(self.max_torque, tau)
                self.limited = True
            self.tau = tau
            ts_ = self.spring_torque()
            net = tau - ts_
            if self.w == 0.0 and abs(net) <= self.c_m:
                w_new = 0.0  # stuck
            else:
                direction = self.w if self.w != 0.0 else net
                w_new = self.w + h * (net - self.f_m * self.w - math.copysign(self.c_m, direction)) / self.j_m
                if self.w != 0.0 and w_new * self.w < 0.0:
                    w_new = 0.0  # friction stops it at zero, it does not reverse it
            self.w = w_new
            self.theta += h * self.w
            self.wq += h * ts_ / self.j_l
            self.q += h * self.wq
        self.max_abs_spring_torque = max(self.max_abs_spring_torque, abs(self.spring_torque()))
        c = self.counts()
        self.vel_meas = (c - self.prev_counts) * TWO_PI / self.cpr / self.ts
        self.prev_counts = c

    def velocity(self):
        return self.vel_meas

    def true_velocity(self):
        return self.w

    def report(self):
        return {"plant": "rotary", "theta_rad": round(self.theta, 6), "link_angle_rad": round(self.q, 6),
                "motor_velocity_rad_s": round(self.w, 6), "link_velocity_rad_s": round(self.wq, 6),
                "max_abs_spring_torque_nm": round(self.max_abs_spring_torque, 3),
                "link_inertia": round(self.j_l, 6), "payload_changes": self.payload_changes}


def make_plant(run_path, patient_mode, seed_override=None):
    run = load_yaml(run_path)
    run_dir = os.path.dirname(os.path.abspath(run_path))
    rig = run.get("rig")
    seed = seed_override if seed_override is not None else int((run.get("sim") or {}).get("seed", 1))
    if rig == "srpar":
        return SrparPlant(run, run_dir, patient_mode, random.Random(seed)), run
    if rig == "fourbythree_joint":
        return RotaryPlant(run, run_dir), run
    raise SystemExit(f"{run_path}: rig '{rig}' is neither srpar nor fourbythree_joint")


# ---------------------------------------------------------------------------------------------
# The object dictionary: maxon's file
# ---------------------------------------------------------------------------------------------

def device_info(path):
    """[DeviceInfo] / [DeviceComissioning] of the INI file (python-canopen keeps only some)."""
    info = {}
    section = None
    with open(path, errors="replace") as f:
        for line in f:
            line = line.strip()
            if line.startswith("["):
                section = line.strip("[]").lower()
            elif "=" in line and section in ("deviceinfo", "devicecomissioning", "dummyusage"):
                k, v = line.split("=", 1)
                info[k.strip().lower()] = v.split(";")[0].strip()
    return info


def parse_int(text):
    return int(text, 0)


class StrictNode(canopen.LocalNode):
    """LocalNode whose every SDO download and upload (and abort) is logged by the drive."""

    def __init__(self, node_id, od, drive):
        super().__init__(node_id, od)
        self.drive = drive

    def set_data(self, index, subindex, data, check_writable=False):
        try:
            super().set_data(index, subindex, data, check_writable)
        except SdoAbortedError as e:
            if check_writable:
                self.drive.log_sdo("write", index, subindex, bytes(data), e.code)
            raise
        if check_writable:
            self.drive.log_sdo("write", index, subindex, bytes(data), None)

    def _find_object(self, index, subindex):
        # python-canopen's ODArray makes up any sub-index 1..255 from its first member: strict,
        # only the sub-indices the file lists exist.
        obj = self.object_dictionary.get(index)
        if obj is not None and not isinstance(obj, ODVariable) and subindex not in obj.subindices:
            raise SdoAbortedError(0x06090011)
        return super()._find_object(index, subindex)

    def get_data(self, index, subindex, check_readable=False):
        try:
            return super().get_data(index, subindex, check_readable)
        except SdoAbortedError as e:
            if check_readable:
                self.drive.log_sdo("read", index, subindex, b"", e.code)
            raise


class Drive:
    def __init__(self, args):
        self.args = args
        self.node_id = args.node_id
        self.desc_path = args.description
        self.info = device_info(args.description)
        product = self.info.get("productname", "")
        self.family = "epos4" if "EPOS4" in product.upper() else "epos2" if "EPOS2" in product.upper() else "other"
        self.od = canopen.import_od(args.description, args.node_id)
        self.plant, self.run_cfg = make_plant(args.run_yaml, args.patient_mode)
        self.ts = self.plant.ts
        self.notes = []
        self.node = StrictNode(self.node_id, self.od, self)
        self.bus = UnixHubBus(args.hub_socket)
        self.network = canopen.Network(self.bus)
        self.network.add_node(self.node)
        # NMT and the heartbeat are done here, not by python-canopen's NmtSlave (whose heartbeat
        # runs on a wall-clock thread): drop its 0x1017 write hook.
        self.node._write_callbacks = [cb for cb in self.node._write_callbacks if getattr(cb, "__self__", None) is not self.node.nmt]
        self.node.add_write_callback(self.on_sdo_write)
        self.var_list = []
        for obj in self.od.values():
            for var in ([obj] if isinstance(obj, ODVariable) else obj.values()):
                self.var_list.append(var)
        self.fill_missing_values(note=True)
        self.motor_data = {}
        # logs
        self.sdo_log = []       # every write (and aborted read)
        self.aborts = []
        self.emcy_log = []
        self.own_nmt = []
        self.nmt_log = []
        self.state_log = []
        self.sessions = []
        self.sync_intervals = []
        self.sync_count = 0
        self.last_sync_wall = None
        self.modes_seen = []
        self.homing = {"method": None, "result": "not run"}
        self.pdo_range = {}
        self.pdo_errors = []
        self.unsimulated_modes = set()
        # drive state
        self.nmt = "INITIALISING"
        self.state = NRTSO
        self.prev_cw = 0
        self.cw = 0
        self.power = False
        self.stop = None        # a stop with the power stage on: {"kind", "ramp", "then"}
        self.stop_done = False
        self.error_code = 0
        self.error_register = 0
        self.history = []
        self.homing_bits = 0x0400  # homing: not started (bit 10 with bits 12, 13 clear)
        self.halted = False
        self.v_demand = 0.0     # velocity demand of the profile [rad/s], PVM / stop ramps
        self.t_drive = 0.0
        self.free_running = True
        self.free_wall0 = None
        self.free_drive0 = 0.0
        self.pdo_cache = None
        self.plant_time = 0.0
        self.next_hb = None
        self.consumers = {}     # node -> {"time_ms", "last", "armed"}
        self.master_lost = False
        self.rpdo_pending = {}
        self.tpdo_last = {}
        self.tpdo_inhibit_until = {}
        self.sync_since = {}
        self.oe_first_sync = None
        # The operator's emergency stop on a digital input (the run file's
        # epos.emergency_stop_input.bit; sim.emergency_stop's press_at / lost_at, counted from the
        # first SYNC in operation enabled outside homing; press_at 0: pressed from power-on). A
        # normally-closed circuit: the bit is 1 while released. EPOS4: 0x60FD; EPOS2: 0x2071:01.
        esi = ((self.run_cfg.get("epos") or {}).get("emergency_stop_input")) or None
        es = ((self.run_cfg.get("sim") or {}).get("emergency_stop")) or {}
        self.estop_bit = None if esi is None else int(esi["bit"])
        self.estop_press_at = float(es.get("press_at", math.inf))
        self.estop_lost_at = float(es.get("lost_at", math.inf))
        self.estop_sync0 = None
        self.estop_object = (0x60FD, 0) if self.has(0x60FD) else (0x2071, 1) if self.has(0x2071, 1) else None
        if self.estop_bit is not None and self.estop_object is None:
            raise SystemExit(f"{args.description}: no digital-input object (0x60FD or 0x2071:01) for "
                             "epos.emergency_stop_input")
        self.stop_requested = False
        self.status_written = 0.0
        self.status_dirty = False
        self.tpdo_sent = 0
        self.rpdo_received = 0
        self.session = None
        self.apply_motor_data()
        self.apply_sets()

    # ----------------------------------------------------------------- OD helpers
    def var(self, index, sub=0):
        obj = self.od.get(index)
        if obj is None:
            return None
        if isinstance(obj, ODVariable):
            return obj if sub == 0 else None
        return obj.subindices.get(sub)

    def has(self, index, sub=0):
        return self.var(index, sub) is not None

    def get(self, index, sub=0, default=None):
        v = self.var(index, sub)
        if v is None:
            return default
        try:
            raw = canopen.LocalNode.get_data(self.node, index, sub)
        except SdoAbortedError:
            return default
        return v.decode_raw(raw)

    def put(self, index, sub, value):
        v = self.var(index, sub)
        if v is None:
            return False
        if v.data_type in dt.INTEGER_TYPES:
            bits = len(v)
            if v.data_type in dt.SIGNED_TYPES:
                lo, hi = -(1 << (bits - 1)), (1 << (bits - 1)) - 1
            else:
                lo, hi = 0, (1 << bits) - 1
            value = max(lo, min(hi, int(value)))
        self.node.data_store.setdefault(index, {})[sub] = v.encode_raw(value)
        return True

    def fill_missing_values(self, indices=None, note=False):
        """Objects the file gives no ParameterValue/DefaultValue: identity and name from
        [DeviceInfo], the device type of a CiA 402 servo drive, 0 for the other numbers."""
        filled = []
        for v in self.var_list:
            if indices is not None and not indices(v.index):
                continue
            if v.value is not None or v.default is not None:
                continue
            value = None
            if (v.index, v.subindex) == (0x1000, 0):
                value = 0x00020192
            elif (v.index, v.subindex) == (0x1018, 1):
                value = parse_int(self.info.get("vendornumber", "0"))
            elif (v.index, v.subindex) == (0x1018, 2):
                value = parse_int(self.info.get("productnumber", "0"))
            elif (v.index, v.subindex) == (0x1018, 3):
                value = parse_int(self.info.get("revisionnumber", "0"))
            elif (v.index, v.subindex) == (0x1018, 4):
                value = parse_int(self.info.get("lss_serialnumber", "0"))
            elif (v.index, v.subindex) == (0x1008, 0):
                value = self.info.get("productname", "")
            elif v.data_type in dt.NUMBER_TYPES:
                value = 0
            if value is None:
                continue
            self.node.data_store.setdefault(v.index, {})[v.subindex] = v.encode_raw(value)
            filled.append(objname(v.index, v.subindex))
            if v.index in (0x1000, 0x1008, 0x1018):
                text = f"{objname(v.index, v.subindex)} not given by the file: {value!r} " + (
                    "(CiA 402 servo drive)" if v.index == 0x1000 else "(from [DeviceInfo])")
                if text not in self.notes:
                    self.notes.append(text)
        if note and filled:
            self.notes.append(f"{len(filled)} objects without a value in the file start at 0 "
                              f"(or from [DeviceInfo]): {', '.join(filled[:12])}{' ...' if len(filled) > 12 else ''}")

    def apply_motor_data(self):
        """What EPOS Studio stores in the drive for the rig's motor and sensors (README, EPOS
        settings), in the drive's own units (EPOS4: 0x6076 in uN m = K_t [uN m/A] x nominal current
        [mA] / 1000, as the file's own 0x3001:05 and 0x3001:01 give it)."""
        if self.args.no_motor_data:
            self.notes.append("motor data: the file's (--no-motor-data)")
            return
        p = self.plant
        sets = []
        if p.kind == "srpar":
            kt_unm = round(p.kt * 1e6)
            nominal_ma = round(p.rated_current * 1e3)
            limit_ma = round(p.i_max * 1e3)
            max_rpm = round(p.max_speed / RPM)
            qs_rpm_s = round(p.quick_stop_deceleration / RPM) if p.quick_stop_deceleration else None
            if self.family == "epos4":
                sets += [(0x3001, 1, nominal_ma), (0x3001, 2, limit_ma), (0x3001, 5, kt_unm),
                         (0x6076, 0, round(kt_unm * nominal_ma / (1000 if self.args.rated_torque_unit == "uNm" else 1e6))),
                         (0x3010, 1, p.cpr // 4),
                         (0x607F, 0, max_rpm), (0x6080, 0, max_rpm)]
            else:
                sets += [(0x6410, 1, nominal_ma), (0x6410, 2, limit_ma), (0x6410, 4, max_rpm),
                         (0x2210, 1, p.cpr // 4), (0x607F, 0, max_rpm)]
            if qs_rpm_s:
                sets.append((0x6085, 0, qs_rpm_s))
        else:
            kt_unm = round(p.motor_kt * 1e6)
            nominal_ma = round(p.motor_rated_torque / p.motor_kt * 1e3)
            limit_ma = round(p.max_torque / (p.gear * p.motor_kt) * 1e3)
            per_unit = 1e3 if self.args.rated_torque_unit == "mNm" else 1e6
            sets += [(0x3001, 1, nominal_ma), (0x3001, 2, limit_ma), (0x3001, 5, kt_unm),
                     (0x6076, 0, round(p.motor_rated_torque * per_unit)), (0x3010, 1, p.cpr // 4)]
        for index, sub, value in sets:
            v = self.var(index, sub)
            if v is None:
                continue
            if (v.min is not None and value < v.min) or (v.max is not None and value > v.max):
                self.notes.append(f"motor data: {objname(index, sub)} = {value} is outside the file's "
                                  f"[{v.min}, {v.max}]: kept the file's {self.get(index, sub)}")
                continue
            self.put(index, sub, value)
            self.motor_data[objname(index, sub)] = value

    def apply_sets(self):
        for item in self.args.set or []:
            key, value = item.split("=", 1)
            if ":" in key:
                i, s = key.split(":")
            else:
                i, s = key, "0"
            index, sub = int(i, 16), int(s, 0)
            if not self.has(index, sub):
                raise SystemExit(f"--set {item}: the file has no {objname(index, sub)}")
            self.put(index, sub, int(value, 0))
            self.motor_data[objname(index, sub)] = int(value, 0)
        self.saved_application = {i: dict(s) for i, s in self.node.data_store.items()}

    # ----------------------------------------------------------------- logs
    def new_session(self, cause):
        if self.session is not None:
            self.session["end"] = self.snapshot()
        self.session = {"index": len(self.sessions), "cause": cause, "wall": round(time.time(), 3),
                        "sdo_writes": 0, "sdo_aborts": [], "emcy": [], "own_nmt_changes": [],
                        "modes_seen": [], "homing": None, "syncs": 0, "states": [self.state],
                        "start_state": self.state,
                        "emergency_stop": {"bit": self.estop_bit, "pressed_sync": None,
                                           "lost_sync": None}}
        self.estop_sync0 = None
        self.sessions.append(self.session)

    def log_sdo(self, op, index, sub, data, code):
        v = self.var(index, sub)
        value = None
        if data:
            try:
                value = v.decode_raw(data) if v is not None and len(data) * 8 == len(v) else None
            except Exception:  # noqa: BLE001 - shown as the bytes below
                value = None
            if value is None or isinstance(value, (bytes, bytearray)):
                # an object the file lacks, or the wrong size: the bytes as the little-endian
                # number they carry
                value = hex(int.from_bytes(data, "little")) if len(data) <= 8 else data.hex()
        entry = {"op": op, "object": objname(index, sub), "value": value,
                 "bytes": len(data), "abort": hex8(code) if code is not None else None,
                 "session": len(self.sessions) - 1, "sync": self.sync_count}
        if code is not None:
            entry["abort_name"] = ABORT_NAMES.get(code, "?")
            self.aborts.append(entry)
            if self.session is not None:
                self.session["sdo_aborts"].append(entry)
            self.status_dirty = True
        if op == "write":
            self.sdo_log.append(entry)
            if self.session is not None:
                self.session["sdo_writes"] += 1

    def set_state(self, new, why):
        if new == self.state:
            return
        self.state_log.append({"from": self.state, "to": new, "why": why, "sync": self.sync_count,
                               "session": len(self.sessions) - 1})
        if not self.args.quiet:
            print(f"strict_epos: {self.state} -> {new} ({why})", file=sys.stderr)
        self.state = new
        if self.session is not None:
            self.session["states"].append(new)
        if new == OE:
            self.oe_first_sync = None

    def set_nmt(self, new, why, own=False):
        if new == self.nmt:
            return
        entry = {"from": self.nmt, "to": new, "why": why, "own": own, "sync": self.sync_count}
        self.nmt_log.append(entry)
        self.status_dirty = True
        if own:
            self.own_nmt.append(entry)
            if self.session is not None:
                self.session["own_nmt_changes"].append(entry)
        self.nmt = new
        if not self.args.quiet:
            print(f"strict_epos: NMT {entry['from']} -> {new} ({why})", file=sys.stderr)

    # ----------------------------------------------------------------- CAN
    def send(self, cob, data):
        self.network.send_message(cob, bytes(data))

    def emcy(self, code, register_bits=0x01, data=b""):
        if self.nmt == "STOPPED":
            return
        if code != 0:
            self.error_register |= register_bits | 0x01
            self.history.insert(0, code)
            n = 0
            while self.has(0x1003, n + 1):
                n += 1
            self.history = self.history[:n]
            self.put(0x1003, 0, len(self.history))
            for k, c in enumerate(self.history):
                self.put(0x1003, k + 1, c)
        else:
            self.error_register = 0
        self.put(0x1001, 0, self.error_register)
        cob = self.get(0x1014, 0, 0x80 + self.node_id) & 0x7FF
        self.send(cob, struct.pack("<HB5s", code, self.error_register, data.ljust(5, b"\0")))
        entry = {"code": hex4(code), "name": EMCY_NAMES.get(code, "?"), "sync": self.sync_count,
                 "state": self.state}
        self.emcy_log.append(entry)
        self.status_dirty = True
        if self.session is not None:
            self.session["emcy"].append(entry)
        if not self.args.quiet:
            print(f"strict_epos: EMCY {hex4(code)} ({entry['name']})", file=sys.stderr)

    # ----------------------------------------------------------------- NMT
    def boot(self, cause, reset_application):
        """Power-on, NMT reset node (application and communication) or reset communication."""
        comm = lambda i: 0x1000 <= i <= 0x1FFF
        if reset_application:
            self.node.data_store = {i: dict(s) for i, s in self.saved_application.items()}
        else:
            for i in list(self.node.data_store):
                if comm(i):
                    del self.node.data_store[i]
            for i, subs in self.saved_application.items():
                if comm(i):
                    self.node.data_store[i] = dict(subs)
        self.fill_missing_values(None if reset_application else comm)
        self.consumers = {}
        self.master_lost = False
        self.rpdo_pending = {}
        self.tpdo_last = {}
        self.sync_since = {}
        self.new_session(cause)
        if reset_application:
            self.error_code = 0
            self.error_register = 0
            self.history = []
            self.power = False
            self.stop = None
            self.plant.count_offset = -self.plant.counts()  # the counter restarts at 0
            self.prev_cw = self.cw = 0
            self.set_state(NRTSO, cause)
            self.set_state(SOD, "transition 1: self-test done")
            self.homing_bits = 0x0400
        self.put(0x1001, 0, self.error_register)
        if self.has(0x1003, 0):
            self.put(0x1003, 0, len(self.history))
            for k, c in enumerate(self.history):
                self.put(0x1003, k + 1, c)
        self.pdo_cache = None
        self.set_nmt("INITIALISING", cause)
        self.send(0x700 + self.node_id, b"\x00")  # boot-up
        self.set_nmt("PRE-OPERATIONAL", "after boot-up")
        hb = self.get(0x1017, 0, 0)
        self.next_hb = self.t_drive + hb * 1e-3 if hb else None
        self.publish()

    def on_nmt(self, data):
        if len(data) < 2:
            return
        cmd, target = data[0], data[1]
        if target not in (0, self.node_id):
            return
        if cmd == 0x01:
            self.set_nmt("OPERATIONAL", "NMT start")
        elif cmd == 0x02:
            self.set_nmt("STOPPED", "NMT stop")
        elif cmd == 0x80:
            self.set_nmt("PRE-OPERATIONAL", "NMT enter pre-operational")
        elif cmd == 0x81:
            self.boot("NMT reset node", True)
        elif cmd == 0x82:
            self.boot("NMT reset communication", False)
        self.write_status(force=True)

    def heartbeat_timers(self):
        hb = self.get(0x1017, 0, 0)
        if hb and self.next_hb is None:
            self.next_hb = self.t_drive + hb * 1e-3
        if hb and self.next_hb is not None and self.t_drive + 1e-9 >= self.next_hb:
            self.send(0x700 + self.node_id, bytes([NMT_CODES[self.nmt]]))
            self.next_hb = max(self.next_hb + hb * 1e-3, self.t_drive)
        for node, c in self.consumers.items():
            if c["armed"] and c["time_ms"] and self.t_drive - c["last"] > c["time_ms"] * 1e-3:
                c["armed"] = False
                self.heartbeat_lost(node, (self.t_drive - c["last"]) * 1e3, c["time_ms"])

    def heartbeat_lost(self, node, silence_ms, time_ms):
        self.master_lost = True
        if not self.args.quiet:
            print(f"strict_epos: heartbeat of node {node} lost: none for {silence_ms:.1f} ms "
                  f"(0x1016 = {time_ms} ms)", file=sys.stderr)
        self.emcy(0x8130, 0x10)
        # CiA 301 0x1029:01, communication error: 0 pre-operational (from operational), 1 no
        # change, 2 stopped.
        if self.has(0x1029, 1):
            behaviour = self.get(0x1029, 1, 0)
            if behaviour == 0 and self.nmt == "OPERATIONAL":
                self.set_nmt("PRE-OPERATIONAL", "heartbeat consumer event, 0x1029:01 = 0", own=True)
            elif behaviour == 2:
                self.set_nmt("STOPPED", "heartbeat consumer event, 0x1029:01 = 2", own=True)
        # CiA 402 0x6007: 1 fault, 2 disable voltage, 3 quick stop
        option = self.get(0x6007, 0, 0)
        if option == 1:
            self.fault(0x8130, "heartbeat lost, 0x6007 = 1", send_emcy=False)
        elif option == 2:
            self.command("disable voltage", "heartbeat lost, 0x6007 = 2")
        elif option == 3:
            self.command("quick stop", "heartbeat lost, 0x6007 = 3")

    # ----------------------------------------------------------------- SDO writes
    def on_sdo_write(self, index, subindex, od, data, **kwargs):
        """Runs after python-canopen's checks (existence, access, size): the file's range, then
        the meaning of the object; raising SdoAbortedError aborts the transfer on the wire."""
        value = od.decode_raw(data) if od.data_type in dt.NUMBER_TYPES else data
        if od.data_type in dt.NUMBER_TYPES:
            if od.max is not None and value > od.max:
                raise SdoAbortedError(0x06090031)
            if od.min is not None and value < od.min:
                raise SdoAbortedError(0x06090032)
        if 0x1400 <= index <= 0x1403 or 0x1800 <= index <= 0x1803:
            self.check_pdo_comm(index, subindex, value)
        elif 0x1600 <= index <= 0x1603 or 0x1A00 <= index <= 0x1A03:
            self.check_pdo_map(index, subindex, value)
        elif index == 0x1016 and subindex >= 1:
            node = (value >> 16) & 0x7F
            if value & 0xFFFF and node:
                for s in range(1, 128):
                    if s != subindex and self.has(0x1016, s):
                        other = self.get(0x1016, s, 0)
                        if other & 0xFFFF and ((other >> 16) & 0x7F) == node:
                            raise SdoAbortedError(0x06040043)
        elif index == 0x1003 and subindex == 0 and value != 0:
            raise SdoAbortedError(0x06090030)
        elif index == 0x1010 and value != 0x65766173:  # "save"
            raise SdoAbortedError(0x08000020)
        elif index == 0x1011 and value != 0x64616F6C:  # "load"
            raise SdoAbortedError(0x08000020)
        elif index == 0x6060:
            supported = self.get(0x6502, 0, 0)
            if supported and (value not in MODE_BIT or not (supported >> MODE_BIT[value]) & 1):
                raise SdoAbortedError(0x06090030)
        elif index == 0x6098 and self.has(0x60E3, 1):
            methods = [self.get(0x60E3, s) for s in range(1, self.get(0x60E3, 0, 0) + 1) if self.has(0x60E3, s)]
            if value not in methods:
                raise SdoAbortedError(0x06090030)
        # accepted: the effects (python-canopen stores the data after this returns)
        self.node.data_store.setdefault(index, {})[subindex] = bytes(data)
        if index == 0x6040:
            self.controlword(value, "SDO")
            self.publish()
        elif index == 0x6060:
            self.set_mode(value)
            self.publish()
        if 0x1400 <= index <= 0x1BFF or index == 0x1005:
            self.pdo_cache = None
        if index == 0x1017:
            self.next_hb = self.t_drive + value * 1e-3 if value else None
        elif index == 0x1016 and subindex >= 1:
            self.master_lost = False
            old, self.consumers = self.consumers, {}
            for s in range(1, 128):
                if self.has(0x1016, s):
                    e = self.get(0x1016, s, 0)
                    node, ms = (e >> 16) & 0x7F, e & 0xFFFF
                    if ms and node:
                        keep = old.get(node)
                        if keep is not None and keep["time_ms"] == ms and s != subindex:
                            self.consumers[node] = keep
                        else:
                            # written: monitoring (re)starts with the next heartbeat
                            self.consumers[node] = {"time_ms": ms, "last": self.t_drive, "armed": False}
        elif index == 0x1003 and subindex == 0:
            self.history = []
        elif index == 0x1011:
            self.notes.append(f"0x1011:{subindex:02X} restore defaults requested (takes effect at reset node)")

    def check_pdo_comm(self, index, sub, value):
        rx = index < 0x1800
        if sub == 1:
            current = self.get(index, 1, 0x80000000)
            if value & 0x20000000:
                raise SdoAbortedError(0x06090030)  # 29-bit identifiers: not supported
            if not (current & 0x80000000) and not (value & 0x80000000) and (current & 0x1FFFFFFF) != (value & 0x1FFFFFFF):
                raise SdoAbortedError(0x06090030)  # COB-ID changed while the PDO is valid
            cob = value & 0x7FF
            if not (value & 0x80000000):
                if (cob <= 0x7F or 0x101 <= cob <= 0x180 or 0x581 <= cob <= 0x5FF or 0x601 <= cob <= 0x67F
                        or 0x6E0 <= cob <= 0x6FF or 0x701 <= cob <= 0x7FF):
                    raise SdoAbortedError(0x06090030)  # a restricted CAN-ID (CiA 301 7.3.5)
                mapping = index + 0x200
                if self.mapped_bits(mapping) > 64:
                    raise SdoAbortedError(0x06040042)
        elif sub == 2:
            if (rx and 241 <= value <= 253) or (not rx and 241 <= value <= 251):
                raise SdoAbortedError(0x06090030)
        elif sub in (3, 5) and not rx:
            if not (self.get(index, 1, 0x80000000) & 0x80000000) and sub == 3:
                raise SdoAbortedError(0x06090030)  # inhibit time while valid

    def mapped_bits(self, mapping):
        n = self.get(mapping, 0, 0)
        return sum(self.get(mapping, s, 0) & 0xFF for s in range(1, n + 1))

    def check_map_entry(self, mapping, word):
        if word == 0:
            return
        rx = mapping < 0x1A00
        index, sub, bits = word >> 16, (word >> 8) & 0xFF, word & 0xFF
        if 1 <= index <= 7:  # dummy entries (CiA 301): only where [DummyUsage] allows them
            if self.info.get(f"dummy{index:04x}", "0") != "1":
                raise SdoAbortedError(0x06040041)
            return
        v = self.var(index, sub)
        if v is None or not v.pdo_mappable:
            raise SdoAbortedError(0x06040041)
        if (rx and not v.writable) or (not rx and not v.readable):
            raise SdoAbortedError(0x06040041)
        if v.data_type in dt.NUMBER_TYPES and len(v) != bits:
            raise SdoAbortedError(0x06040041)

    def check_pdo_map(self, index, sub, value):
        comm = index - 0x200
        valid = not (self.get(comm, 1, 0x80000000) & 0x80000000)
        if valid:
            raise SdoAbortedError(0x06010000)  # mapping of a valid PDO
        if sub == 0:
            bits = 0
            for s in range(1, value + 1):
                word = self.get(index, s, 0)
                self.check_map_entry(index, word)
                bits += word & 0xFF
            if bits > 64:
                raise SdoAbortedError(0x06040042)
        else:
            if self.get(index, 0, 0) != 0:
                raise SdoAbortedError(0x06010000)  # entries only while the count is 0
            self.check_map_entry(index, value)

    # ----------------------------------------------------------------- CiA 402
    def quick_stop_option(self):
        if self.has(0x605A):
            return self.get(0x605A, 0, 2)
        return 2  # CiA 402's default where the file has no 0x605A

    def decel(self, index):
        """A deceleration object [rpm/s on maxon drives, 0x60AA] in rad/s^2."""
        return max(1.0, float(self.get(index, 0, 10000))) * RPM

    def fault(self, code, why, send_emcy=True):
        if self.state in (FAULT, FRA):
            return
        self.error_code = code
        self.put(0x603F, 0, code)
        if send_emcy:
            self.emcy(code)
        self.set_state(FRA, f"transition 13: {why}")
        reaction = self.get(0x605E, 0, 2) if self.has(0x605E) else 2
        if not self.power or reaction == 0:
            self.power = False
            self.stop = None
            self.set_state(FAULT, "transition 14: fault reaction done")
        else:
            self.start_stop("fault", {1: "profile", 2: "quick", 3: "current", 4: "current"}.get(reaction, "quick"), FAULT)
        self.publish()

    def start_stop(self, kind, ramp, then):
        """A stop with the power stage on: the velocity demand ramps to 0 (velocity modes) or the
        torque is taken away (torque mode), then `then` (a state, or None to stay)."""
        self.stop = {"kind": kind, "ramp": ramp, "then": then}
        self.stop_done = False
        if self.mode() != 10:
            self.v_demand = self.plant.true_velocity()

    def command(self, name, why):
        """A device control command (CiA 402-2 table) applied to the state machine."""
        s = self.state
        if s in (NRTSO, FRA, FAULT):
            return
        if name == "disable voltage":
            if s in (RTSO, SO, OE, QSA):
                self.power = False
                self.stop = None
                self.set_state(SOD, f"transition {dict([(RTSO, 7), (SO, 10), (OE, 9), (QSA, 12)])[s]}: disable voltage ({why})")
        elif name == "quick stop":
            if s in (RTSO, SO):
                self.set_state(SOD, f"transition {7 if s == RTSO else 10}: quick stop ({why})")
                self.power = False
                self.stop = None
            elif s == OE:
                option = self.quick_stop_option()
                self.set_state(QSA, f"transition 11: quick stop, 0x605A = {option} ({why})")
                if option == 0:
                    self.power = False
                    self.stop = None
                    self.set_state(SOD, "transition 12: quick stop option 0 (disable drive function)")
                else:
                    ramp = {1: "profile", 2: "quick", 3: "current", 4: "current", 5: "profile", 6: "quick",
                            7: "current", 8: "current"}.get(option, "quick")
                    self.start_stop("quick stop", ramp, SOD if option <= 4 else None)
        elif name == "shutdown":
            if s == SOD:
                self.set_state(RTSO, f"transition 2: shutdown ({why})")
            elif s == SO:
                self.set_state(RTSO, f"transition 6: shutdown ({why})")
            elif s == OE:
                self.disable_reaction(0x605B, f"transition 8: shutdown ({why})", RTSO)
        elif name == "switch on":
            if s == RTSO:
                self.set_state(SO, f"transition 3: switch on ({why})")
            elif s == OE:
                self.disable_reaction(0x605C, f"transition 5: disable operation ({why})", SO)
        elif name == "enable operation":
            if s == RTSO:
                self.set_state(SO, f"transition 3: switch on + enable operation ({why})")
                s = SO
            if s == SO:
                self.enter_oe(f"transition 4: enable operation ({why})")
            elif s == QSA and self.quick_stop_option() >= 5:
                self.stop = None
                self.enter_oe(f"transition 16: enable operation from quick stop active ({why})")

    def disable_reaction(self, option_index, why, to):
        option = self.get(option_index, 0, 0) if self.has(option_index) else 0
        self.set_state(to, why + f", {hex4(option_index)} = {option}")
        if option == 1 and self.power:
            self.start_stop("disable", "profile", None)  # slow down, then the power stage off
        else:
            self.power = False
            self.stop = None

    def enter_oe(self, why):
        self.set_state(OE, why)
        self.power = True
        self.stop = None
        self.v_demand = self.plant.true_velocity()
        self.halted = False
        if self.mode() == 6:
            self.homing_bits = 0x0400  # not started

    def controlword(self, cw, source):
        prev = self.prev_cw
        self.prev_cw = cw
        self.cw = cw
        if self.state == FAULT:
            if cw & 0x80 and not prev & 0x80:
                self.error_code = 0
                self.put(0x603F, 0, 0)
                self.emcy(0x0000)
                self.set_state(SOD, f"transition 15: fault reset, bit 7 rising ({source})")
            return
        if self.state in (FRA, NRTSO):
            return
        if cw & 0x80:
            return  # fault reset (bit 7) outside fault: no transition
        if cw & 0x02 == 0:
            self.command("disable voltage", f"controlword {hex4(cw)} by {source}")
        elif cw & 0x04 == 0:
            self.command("quick stop", f"controlword {hex4(cw)} by {source}")
        elif cw & 0x01 == 0:
            self.command("shutdown", f"controlword {hex4(cw)} by {source}")
        elif cw & 0x08 == 0:
            self.command("switch on", f"controlword {hex4(cw)} by {source}")
        else:
            self.command("enable operation", f"controlword {hex4(cw)} by {source}")
        # mode-specific bits in operation enabled
        if self.state == OE:
            halt = bool(cw & 0x0100)
            if halt and not self.halted:
                self.v_demand = self.plant.true_velocity()
            self.halted = halt
            if self.mode() == 6 and cw & 0x10 and not prev & 0x10 and not halt:
                self.start_homing()
        else:
            self.halted = False

    def mode(self):
        return self.get(0x6061, 0, 0)

    def set_mode(self, m):
        self.put(0x6061, 0, m)
        if m not in self.modes_seen:
            self.modes_seen.append(m)
        if self.session is not None and m not in self.session["modes_seen"]:
            self.session["modes_seen"].append(m)
        if m == 6:
            self.homing_bits = 0x0400
        self.v_demand = self.plant.true_velocity()
        if m not in (3, 6, 9, 10):
            self.unsimulated_modes.add(m)

    def start_homing(self):
        method = self.get(0x6098, 0, 0)
        actual = 37 if self.family == "epos4" else 35
        home_index = 0x30B0 if self.family == "epos4" else 0x2081
        result = {"method": method, "session": len(self.sessions) - 1, "sync": self.sync_count}
        if method == actual and self.has(home_index):
            home = self.get(home_index, 0, 0)
            self.plant.count_offset = home - self.plant.counts()
            self.homing_bits = 0x1400  # attained (12) + target reached (10)
            result.update(result="attained", home_position=home,
                          how=f"actual position: position actual := {hex4(home_index)} = {home}")
        else:
            self.homing_bits = 0x2400  # homing error (13), velocity 0 (10)
            result.update(result="error", how=f"method {method} is not simulated by this drive (only {actual}, actual position)")
        self.homing = result
        if self.session is not None:
            self.session["homing"] = result
        if not self.args.quiet:
            print(f"strict_epos: homing method {method}: {result['result']} ({result['how']})", file=sys.stderr)

    def statusword(self):
        sw = STATE_BITS[self.state] | 0x0200  # remote
        if self.state in (RTSO, SO, OE):
            sw |= 0x0020  # quick stop not active
        if self.power:
            sw |= 0x0010  # voltage enabled: the power stage is on
        if self.plant.limited and self.power:
            sw |= 0x0800  # internal limit active
        m = self.mode()
        if self.state == OE:
            if m == 6:
                sw |= self.homing_bits
                if self.halted and abs(self.plant.true_velocity()) < 1e-3:
                    sw |= 0x0400
            elif m in (9, 10):
                sw |= 0x1000  # drive follows the command value
            elif m == 3:
                target = self.velocity_target()
                v = self.plant.velocity()
                window = self.get(0x606D, 0, 20) * self.velocity_unit() if self.has(0x606D) else 20 * RPM
                goal = 0.0 if self.halted else target
                if abs(v - goal) <= window and abs(self.v_demand - goal) < 1e-9:
                    sw |= 0x0400
                threshold = self.get(0x606F, 0, 0) * self.velocity_unit() if self.has(0x606F) else window
                if abs(v) <= threshold:
                    sw |= 0x1000  # speed is 0
        elif self.state == QSA and self.stop_done:
            sw |= 0x0400  # the quick stop has finished
        return sw

    # ----------------------------------------------------------------- units
    def velocity_unit(self):
        """rad/s per unit of 0x60FF/0x606C: 0x60A9 (prefix byte, rev/min) or rpm."""
        if self.has(0x60A9):
            u = self.get(0x60A9, 0, 0x00B44700)
            prefix = struct.unpack("b", bytes([(u >> 24) & 0xFF]))[0]
            return RPM * 10.0 ** prefix
        return RPM

    def velocity_target(self):
        v = self.get(0x60FF, 0, 0) * self.velocity_unit()
        limit = self.get(0x607F, 0, 0) * RPM if self.has(0x607F) else 0.0
        if limit > 0 and abs(v) > limit:
            v = math.copysign(limit, v)  # the max profile velocity (rpm, as EPOS Studio stores it)
        return v

    def rated_torque(self):
        """0x6076 in N m: uN m on the EPOS4 (K_t x nominal current, as the file's own motor data
        give it: 0x3001:05 [uN m/A] x 0x3001:01 [mA] / 1000 = 0x6076), or CiA 402's mN m with
        --rated-torque-unit mNm."""
        return self.get(0x6076, 0, 0) * (1e-3 if self.args.rated_torque_unit == "mNm" else 1e-6)

    def torque_gear(self):
        return self.plant.gear if self.plant.kind == "rotary" else 1.0

    # ----------------------------------------------------------------- one sample
    def demand(self):
        """What the power stage does in this sample: (kind, value) for the plant."""
        if not self.power:
            return None, 0.0
        m = self.mode()
        dt_ = self.ts
        if self.stop is not None:
            ramp = self.stop["ramp"]
            if m == 10 and ramp in ("profile", "quick"):
                # torque mode: the stop takes the torque away (the motor coasts)
                return self.finish_stop_if(abs(self.plant.true_velocity()) < 0.01, ("torque", 0.0))
            if ramp == "current":
                return self.finish_stop_if(abs(self.plant.true_velocity()) < 0.01, ("brake", 0.0))
            a = self.decel(0x6085 if ramp == "quick" else 0x6084) * dt_
            self.v_demand = 0.0 if abs(self.v_demand) <= a else self.v_demand - math.copysign(a, self.v_demand)
            return self.finish_stop_if(self.v_demand == 0.0 and abs(self.plant.true_velocity()) < 0.5,
                                       ("velocity", self.v_demand))
        if self.state == QSA:
            return ("torque", 0.0) if m == 10 else ("velocity", 0.0)
        if self.state != OE:
            return None, 0.0
        if m == 9:
            if self.halted:
                a = self.decel(0x6084) * dt_
                self.v_demand = 0.0 if abs(self.v_demand) <= a else self.v_demand - math.copysign(a, self.v_demand)
                return "velocity", self.v_demand
            self.v_demand = self.velocity_target()
            return "velocity", self.v_demand
        if m == 3:
            goal = 0.0 if self.halted else self.velocity_target()
            v = self.v_demand
            if v * goal < 0:
                goal_now = 0.0  # reversing: decelerate to 0 first
            else:
                goal_now = goal
            speeding_up = abs(goal_now) > abs(v)
            a = (self.decel(0x6083) if speeding_up else self.decel(0x6084)) * dt_
            diff = goal_now - v
            self.v_demand = goal_now if abs(diff) <= a else v + math.copysign(a, diff)
            return "velocity", self.v_demand
        if m == 10:
            if self.halted:
                return "torque", 0.0
            tau = self.get(0x6071, 0, 0) / 1000.0 * self.rated_torque() * self.torque_gear()
            return "torque", tau
        return "velocity", 0.0  # homing at the actual position, or a mode not simulated: hold

    def finish_stop_if(self, done, out):
        if done and not self.stop_done:
            self.stop_done = True
            then, kind = self.stop["then"], self.stop["kind"]
            if kind == "fault":
                self.power = False
                self.stop = None
                self.set_state(FAULT, "transition 14: fault reaction done")
                return None, 0.0
            if kind == "disable":
                self.power = False
                self.stop = None
                return None, 0.0
            if then == SOD:
                self.power = False
                self.stop = None
                self.set_state(SOD, "transition 12: quick stop completed")
                return None, 0.0
            if not self.args.quiet:
                print("strict_epos: quick stop complete (standstill, staying in quick stop active)", file=sys.stderr)
        if self.stop_done and self.stop is not None and self.stop["then"] is None and self.state == QSA:
            return ("torque", 0.0) if self.mode() == 10 else ("velocity", 0.0)
        return out

    def step_plant(self):
        kind, value = self.demand()
        if self.plant.kind == "rotary":
            if self.state == OE and self.oe_first_sync is None:
                self.oe_first_sync = self.sync_count
            if self.oe_first_sync is not None:
                self.plant.mount_payloads((self.sync_count - self.oe_first_sync) * self.ts)
        self.plant.step(kind, value)
        self.plant_time += self.ts

    def estop_time(self):
        """[s] since the first SYNC in operation enabled outside homing (None before it)."""
        return None if self.estop_sync0 is None else (self.sync_count - self.estop_sync0) * self.ts

    def estop_lost(self):
        t = self.estop_time()
        return self.estop_bit is not None and t is not None and t >= self.estop_lost_at - 1e-12

    def publish_digital_inputs(self):
        if self.estop_bit is None:
            return
        if self.estop_sync0 is None and self.state == OE and self.mode() != 6:
            self.estop_sync0 = self.sync_count
        t = self.estop_time()
        released = self.estop_press_at > 0.0 and (t is None or t < self.estop_press_at - 1e-12)
        log = self.session["emergency_stop"] if self.session is not None else {}
        if not released and log.get("pressed_sync") is None:
            log["pressed_sync"] = self.sync_count
        if self.estop_lost() and log.get("lost_sync") is None:
            log["lost_sync"] = self.sync_count
        index, sub = self.estop_object
        self.put(index, sub, (1 << self.estop_bit) if released else 0)

    def publish(self):
        """The drive's measurements and state into the object dictionary."""
        self.publish_digital_inputs()
        p = self.plant
        self.put(0x6041, 0, self.statusword())
        pos = p.counts() + p.count_offset
        self.put(0x6064, 0, pos)
        unit = self.velocity_unit()
        self.put(0x606C, 0, round(p.velocity() / unit))
        if self.has(0x606B):
            self.put(0x606B, 0, round(self.v_demand / unit))
        if p.kind == "srpar":
            ma = round(p.current * 1000.0) if self.power else 0
            mv = p.pot_millivolts()
            if self.has(0x30D1, 2):
                self.put(0x30D1, 1, ma)
                self.put(0x30D1, 2, ma)
            if self.has(0x6078):
                self.put(0x6078, 0, ma)
            for idx in (0x3160, 0x207C):
                if self.has(idx, 1):
                    self.put(idx, 1, mv)
            tau = p.current * p.kt
        else:
            tau = p.tau if self.power else 0.0
            if self.has(0x60E4, 1):
                self.put(0x60E4, 1, pos)
                self.put(0x60E4, 2, p.link_counts())
            if self.has(0x30D1, 2):
                ma = round(tau / p.torque_per_amp() * 1000.0)
                self.put(0x30D1, 1, ma)
                self.put(0x30D1, 2, ma)
        rated = self.rated_torque() * self.torque_gear()
        if self.has(0x6077) and rated > 0:
            self.put(0x6077, 0, round(tau / rated * 1000.0))

    # ----------------------------------------------------------------- PDOs
    def pdo_valid(self, comm):
        return self.has(comm, 1) and not (self.get(comm, 1, 0x80000000) & 0x80000000)

    def mapping(self, index):
        out = []
        for s in range(1, self.get(index, 0, 0) + 1):
            w = self.get(index, s, 0)
            out.append((w >> 16, (w >> 8) & 0xFF, w & 0xFF))
        return out

    def pdo_config(self):
        """The PDO set-up as the SDO writes left it (rebuilt after any write to 0x1005, 0x14xx-0x1Bxx
        and at every reset)."""
        if self.pdo_cache is None:
            rx, tx = {}, []
            for n in range(4):
                if self.pdo_valid(0x1400 + n):
                    rx[self.get(0x1400 + n, 1, 0) & 0x7FF] = n
                if self.pdo_valid(0x1800 + n):
                    tx.append((n, self.get(0x1800 + n, 1, 0) & 0x7FF, self.get(0x1800 + n, 2, 255),
                               self.get(0x1800 + n, 3, 0) if self.has(0x1800 + n, 3) else 0,
                               self.mapping(0x1A00 + n)))
            self.pdo_cache = {"rx": rx, "rx_map": {n: self.mapping(0x1600 + n) for n in rx.values()},
                              "rx_type": {n: self.get(0x1400 + n, 2, 255) for n in rx.values()},
                              "tx": tx, "sync": self.get(0x1005, 0, 0x80) & 0x7FF}
        return self.pdo_cache

    def on_rpdo(self, n, data):
        cfg = self.pdo_config()
        entries = cfg["rx_map"][n]
        need = (sum(b for _, _, b in entries) + 7) // 8
        if len(data) < need:
            self.pdo_errors.append({"pdo": f"RPDO{n + 1}", "len": len(data), "mapped": need, "sync": self.sync_count})
            self.emcy(0x8210, 0x10)
            return
        if len(data) > need:
            self.pdo_errors.append({"pdo": f"RPDO{n + 1}", "len": len(data), "mapped": need, "sync": self.sync_count})
            self.emcy(0x8220, 0x10)
        self.rpdo_received += 1
        if cfg["rx_type"][n] <= 240:
            self.rpdo_pending[n] = (entries, bytes(data))  # applied at the next SYNC
        else:
            self.apply_rpdo(entries, bytes(data))
            self.publish()

    def apply_rpdo(self, entries, data):
        off = 0
        cw = None
        for index, sub, bits in entries:
            nbytes = bits // 8
            chunk = data[off:off + nbytes]
            off += nbytes
            if 1 <= index <= 7:
                continue
            v = self.var(index, sub)
            if v is None:
                continue
            self.node.data_store.setdefault(index, {})[sub] = chunk
            value = v.decode_raw(chunk)
            if v.data_type in dt.NUMBER_TYPES and ((v.max is not None and value > v.max) or (v.min is not None and value < v.min)):
                r = self.pdo_range.setdefault(objname(index, sub), {"count": 0, "min_seen": value, "max_seen": value,
                                                                    "file_low": v.min, "file_high": v.max})
                r["count"] += 1
                r["min_seen"] = min(r["min_seen"], value)
                r["max_seen"] = max(r["max_seen"], value)
            if index == 0x6040:
                cw = value
            elif index == 0x6060:
                self.set_mode(value)
        if cw is not None:
            self.controlword(cw, "RPDO")

    def tpdo_payload(self, entries):
        out = b""
        store = self.node.data_store
        for index, sub, bits in entries:
            raw = store.get(index, {}).get(sub)
            if raw is None:
                try:
                    raw = canopen.LocalNode.get_data(self.node, index, sub)
                except SdoAbortedError:
                    raw = b""
            out += raw[:bits // 8].ljust(bits // 8, b"\0")
        return out

    def send_tpdos(self, on_sync):
        if self.nmt != "OPERATIONAL":
            return
        for n, cob, ttype, inhibit_100us, entries in self.pdo_config()["tx"]:
            if self.estop_lost() and entries and entries[0][0] in (0x60FD, 0x2071):
                continue  # the switch's data lost (sim.emergency_stop.lost_at): its PDO stops
            if on_sync and 1 <= ttype <= 240:
                k = self.sync_since.get(n, 0) + 1
                if k >= ttype:
                    k = 0
                    self.send(cob, self.tpdo_payload(entries))
                    self.tpdo_sent += 1
                self.sync_since[n] = k
            elif (on_sync and ttype == 0) or (ttype >= 254):
                payload = self.tpdo_payload(entries)
                if payload != self.tpdo_last.get(n):
                    inhibit = inhibit_100us * 1e-4 if ttype >= 254 else 0.0
                    if self.t_drive + 1e-12 < self.tpdo_inhibit_until.get(n, -1.0):
                        continue
                    self.tpdo_last[n] = payload
                    self.tpdo_inhibit_until[n] = self.t_drive + inhibit
                    self.send(cob, payload)
                    self.tpdo_sent += 1

    # ----------------------------------------------------------------- SYNC
    def on_sync(self, wall):
        if self.last_sync_wall is not None and len(self.sync_intervals) < 2_000_000:
            self.sync_intervals.append((wall - self.last_sync_wall) * 1e6)
        self.last_sync_wall = wall
        self.sync_count += 1
        if self.session is not None:
            self.session["syncs"] += 1
        # the drive's clock: one sample per SYNC
        self.t_drive += self.ts
        self.free_running = False
        self.free_wall0 = None
        if self.nmt == "OPERATIONAL":
            for n in sorted(self.rpdo_pending):
                entries, data = self.rpdo_pending[n]
                self.apply_rpdo(entries, data)
            self.rpdo_pending = {}
        # the plant has caught up with the clock by this SYNC; sample, send, then step
        self.publish()
        self.send_tpdos(True)
        self.step_plant()
        self.plant_time = self.t_drive
        self.heartbeat_timers()

    def idle(self, wall):
        if self.last_sync_wall is None or wall - self.last_sync_wall > 0.020:
            if self.free_wall0 is None:
                # free-running from the last SYNC (its 20 ms count), or from the start
                self.free_running = True
                self.free_wall0 = self.last_sync_wall if self.last_sync_wall is not None else wall
                self.free_drive0 = self.t_drive
            self.t_drive = self.free_drive0 + (wall - self.free_wall0)
            # The plant moves on this clock unless the drive is powered for a live master's
            # commands (lock-step: those move it only with their SYNCs): a coasting motor, a
            # stop ramp and a drive whose master is lost move on.
            moving = not self.power or self.master_lost or self.stop is not None
            while self.plant_time + self.ts <= self.t_drive:
                if moving:
                    self.step_plant()
                    self.publish()
                    self.send_tpdos(False)
                else:
                    self.plant_time = self.t_drive
                    break
            if not moving:
                self.plant_time = self.t_drive
        self.heartbeat_timers()
        self.send_tpdos(False)

    def on_heartbeat(self, node, data):
        c = self.consumers.get(node)
        if c is not None:
            c["last"] = self.t_drive
            c["armed"] = True  # CiA 301: monitoring starts with the first heartbeat
            self.master_lost = False

    # ----------------------------------------------------------------- main loop
    def dispatch(self, msg, wall):
        cob = msg.arbitration_id
        if msg.is_error_frame or msg.is_remote_frame or msg.is_extended_id:
            return
        data = bytes(msg.data)
        if cob == 0x000:
            self.on_nmt(data)
            return
        if self.nmt == "STOPPED":
            if (cob & 0x780) == 0x700:
                self.on_heartbeat(cob & 0x7F, data)
            return
        cfg = self.pdo_config()
        if cob == cfg["sync"]:
            self.on_sync(wall)
            return
        if cob == 0x600 + self.node_id:
            self.node.sdo.on_request(cob, bytearray(data), wall)
            return
        if (cob & 0x780) == 0x700:
            self.on_heartbeat(cob & 0x7F, data)
            return
        if self.nmt == "OPERATIONAL" and cob in cfg["rx"]:
            self.on_rpdo(cfg["rx"][cob], data)

    def initial(self):
        state = INITIAL_STATES.get(self.args.initial_state) if self.args.initial_state else None
        if state is None:
            self.boot("power-on", True)
            return
        # As a crashed master leaves the drive: NMT operational with the heartbeat running, the
        # mode of the run, the CiA 402 state given, no boot-up message (the drive kept power).
        self.new_session(f"started in '{state}' (--initial-state)")
        self.plant.count_offset = -self.plant.counts()
        self.set_nmt("OPERATIONAL", "--initial-state: as the crashed master left it")
        mode = self.args.initial_mode
        if mode is None:
            mode = 10 if self.plant.kind == "rotary" else (9 if self.family == "epos4" else 3)
        if self.has(0x6060):
            self.put(0x6060, 0, mode)
        self.set_mode(mode)
        self.put(0x1017, 0, 10)
        self.next_hb = 0.01
        self.state = state
        self.session["start_state"] = state
        self.session["states"] = [state]
        self.power = state in (OE, QSA)
        if state == QSA:
            self.stop = {"kind": "quick stop", "ramp": "quick", "then": None}
            self.stop_done = True
        if state == FAULT:
            code = self.args.initial_fault_code
            self.error_code = code
            self.put(0x603F, 0, code)
            self.error_register = 0x11 if code == 0x8130 else 0x01
            self.history = [code]
            self.put(0x1003, 0, 1)
            self.put(0x1003, 1, code)
            self.put(0x1001, 0, self.error_register)
        self.prev_cw = {SOD: 0x0000, RTSO: 0x0006, SO: 0x0007, OE: 0x000F, QSA: 0x0002, FAULT: 0x0000}[state]
        self.cw = self.prev_cw
        self.state_log.append({"from": None, "to": state, "why": "--initial-state", "sync": 0, "session": 0})
        self.publish()

    def snapshot(self):
        return {"cia402_state": self.state, "statusword": hex4(self.statusword()), "nmt_state": self.nmt,
                "mode": self.mode(), "sync": self.sync_count}

    def summary(self):
        iv = self.sync_intervals
        if self.session is not None:
            self.session["end"] = self.snapshot()
        codes = {}
        for e in self.emcy_log:
            codes[e["code"]] = codes.get(e["code"], 0) + 1
        return {
            "description": os.path.basename(self.desc_path),
            "product": self.info.get("productname"), "family": self.family,
            "revision": self.info.get("revisionnumber"), "node_id": self.node_id,
            "cia402_state": self.state, "statusword": hex4(self.statusword()), "nmt_state": self.nmt,
            "mode": self.mode(), "modes_seen": self.modes_seen,
            "initial_state": self.args.initial_state or "power-on",
            "emcy": {"count": len(self.emcy_log), "codes": codes, "list": self.emcy_log},
            "own_nmt_changes": self.own_nmt,
            "nmt_log": self.nmt_log,
            "sdo": {"writes": len(self.sdo_log), "aborts": len(self.aborts),
                    "first_abort": self.aborts[0] if self.aborts else None,
                    "abort_list": self.aborts},
            "sync": {"count": self.sync_count,
                     "interval_us_p50": None if not iv else round(percentile(iv, 50), 1),
                     "interval_us_p99": None if not iv else round(percentile(iv, 99), 1),
                     "interval_us_max": None if not iv else round(max(iv), 1)},
            "pdo": {"rpdos": self.rpdo_received, "tpdos": self.tpdo_sent, "length_errors": self.pdo_errors,
                    "values_outside_file_range": self.pdo_range},
            "homing": self.homing,
            "modes_not_simulated": sorted(self.unsimulated_modes),
            "state_changes": self.state_log[-200:],
            "sessions": self.sessions,
            "plant": self.plant.report(),
            "motor_data": self.motor_data,
            "notes": self.notes,
        }

    def write_status(self, force=False):
        path = self.args.status_file
        if not path:
            return
        now = time.monotonic()
        if not force and not (self.status_dirty and now - self.status_written > 0.05) and now - self.status_written < 0.5:
            return
        self.status_written = now
        self.status_dirty = False
        tmp = path + ".tmp"
        with open(tmp, "w") as f:
            json.dump(self.summary(), f)
        os.replace(tmp, path)

    def print_log(self, out):
        print(f"strict_epos: SDO writes ({len(self.sdo_log)}) and aborts ({len(self.aborts)}):", file=out)
        for e in self.sdo_log:
            res = "ok" if e["abort"] is None else f"ABORT {e['abort']} ({e['abort_name']})"
            print(f"  [{e['session']}] write {e['object']} = {e['value']} ({e['bytes']} B): {res}", file=out)
        for e in self.aborts:
            if e["op"] == "read":
                print(f"  [{e['session']}] read  {e['object']}: ABORT {e['abort']} ({e['abort_name']})", file=out)
        print(f"strict_epos: EMCY sent: {len(self.emcy_log)}" +
              "".join(f"\n  {e['code']} ({e['name']}) at SYNC {e['sync']} in '{e['state']}'" for e in self.emcy_log), file=out)
        print(f"strict_epos: NMT changes by the drive itself: {len(self.own_nmt)}" +
              "".join(f"\n  {e['from']} -> {e['to']} ({e['why']})" for e in self.own_nmt), file=out)

    def run(self):
        deadline = time.monotonic() + self.args.timeout if self.args.timeout else None
        self.initial()
        self.write_status(force=True)
        while not self.stop_requested:
            try:
                msg = self.bus.recv(0.001)
            except Exception as e:  # noqa: BLE001 - the hub went away
                self.notes.append(f"bus: {e}")
                break
            wall = time.monotonic()
            if msg is not None:
                self.dispatch(msg, wall)
            self.idle(wall)
            self.write_status()
            if deadline is not None and wall > deadline:
                self.notes.append(f"--timeout {self.args.timeout} s reached")
                break
        s = self.summary()
        self.write_status(force=True)
        self.print_log(sys.stderr)
        print(json.dumps(s, indent=1))
        sys.stdout.flush()
        try:
            self.bus.shutdown()
        except Exception:  # noqa: BLE001
            pass


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("description")
    ap.add_argument("hub_socket")
    ap.add_argument("node_id", type=int)
    ap.add_argument("run_yaml")
    ap.add_argument("--timeout", type=float, default=0.0, help="exit after this many seconds (0: never)")
    ap.add_argument("--initial-state", choices=sorted(INITIAL_STATES))
    ap.add_argument("--initial-fault-code", type=lambda s: int(s, 0), default=0x8130)
    ap.add_argument("--initial-mode", type=int)
    ap.add_argument("--set", action="append", metavar="INDEX[:SUB]=VALUE")
    ap.add_argument("--no-motor-data", action="store_true")
    ap.add_argument("--rated-torque-unit", default="uNm", choices=["uNm", "mNm"],
                    help="the unit of 0x6076: the EPOS4's uN m (default), or CiA 402's mN m (to run a "
                         "master that assumes mN m through the rest of its CST path)")
    ap.add_argument("--patient-mode", default="fixed", choices=["fixed", "resistive", "passive"])
    ap.add_argument("--status-file")
    ap.add_argument("--quiet", action="store_true")
    args = ap.parse_args(argv)
    drive = Drive(args)

    def stop(signum, frame):
        drive.stop_requested = True
    signal.signal(signal.SIGTERM, stop)
    signal.signal(signal.SIGINT, stop)
    drive.run()
    return 0


if __name__ == "__main__":
    sys.exit(main())
