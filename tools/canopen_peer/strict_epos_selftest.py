"""Self-test of strict_epos.py (the strict maxon EPOS of the test suite), from python-canopen's
RemoteNode as its master over the seactl hub: the drive itself is checked before any seactl
run is judged against it.

usage: strict_epos_selftest.py EPOS4_DCF HUB_SOCKET SRPAR_RUN_YAML ROTARY_RUN_YAML
  EPOS4_DCF: maxon's EPOS4 50/15 DCF (tools/device_descriptions.sh); the run files are those the
  drive reads its plant from (config/srpar/run_epos_virtual.yaml, config/fourbythree/...).
Checks, each printed ok/FAIL:
  - boot-up at power-on, identity and name as the file gives them (segmented upload)
  - every abort code on the wire: object / sub-index missing, read-only, wrong size, above
    HighLimit, below LowLimit, an unsupported mode or homing method, the PDO mapping rules
  - heartbeat producer (0x1017), NMT start / reset communication / reset node
  - the CiA 402 state machine by SDO: transitions 2-12, 3+4, 15, 16, quick stop options 6 and 2,
    a command without a transition, fault reset on the rising edge of bit 7
  - the heartbeat consumer: 0x6007 = 1 (fault) and 3 (quick stop), EMCY 0x8130, 0x1029 (NMT to
    pre-operational by the drive itself)
  - PDOs mapped by SDO the master's way: an RPDO applied at the next SYNC, TPDOs on every SYNC,
    CSV following its target, PVM ramping at 0x6083, homing method 37 (actual position) and the
    error of another method
  - the rotary joint in CST (torque per mille of 0x6076, the link encoder on 0x60E4:02)
  - every --initial-state, kept through NMT reset communication
  - the drive's own summary (SIGTERM): its abort log, EMCY count, own NMT changes, SYNC count
Exit 0 if every check passed."""
import json
import os
import signal
import struct
import subprocess
import sys
import threading
import time

import canopen
from canopen.sdo import SdoAbortedError

from unix_hub_bus import connect_network

HERE = os.path.dirname(os.path.abspath(__file__))
DRIVE = os.path.join(HERE, "strict_epos.py")
NODE = 1
MASTER = 126
failures = []


def check(ok, what):
    print(("  ok   " if ok else "  FAIL ") + what, flush=True)
    if not ok:
        failures.append(what)
    return ok


class Peer:
    def __init__(self, network):
        self.network = network
        self.node = canopen.RemoteNode(NODE, canopen.ObjectDictionary())
        network.add_node(self.node)
        self.node.sdo.RESPONSE_TIMEOUT = 1.0
        self.lock = threading.Lock()
        self.heartbeats = []
        self.emcy = []
        self.tpdo = {1: [], 2: []}
        network.subscribe(0x700 + NODE, self._hb)
        network.subscribe(0x80 + NODE, self._emcy)
        network.subscribe(0x180 + NODE, lambda i, d, t: self._tpdo(1, d))
        network.subscribe(0x280 + NODE, lambda i, d, t: self._tpdo(2, d))

    def _hb(self, can_id, data, ts):
        with self.lock:
            self.heartbeats.append((time.monotonic(), bytes(data)))

    def _emcy(self, can_id, data, ts):
        with self.lock:
            self.emcy.append(struct.unpack_from("<H", data, 0)[0])

    def _tpdo(self, n, data):
        with self.lock:
            self.tpdo[n].append(bytes(data))

    def up(self, index, sub, fmt):
        return struct.unpack(fmt, self.node.sdo.upload(index, sub))[0]

    def dl(self, index, sub, fmt, value):
        self.node.sdo.download(index, sub, struct.pack(fmt, value))

    def abort(self, what, fn, code):
        try:
            fn()
        except SdoAbortedError as e:
            return check(e.code == code, f"{what}: abort 0x{e.code:08X} on the wire (0x{code:08X})")
        return check(False, f"{what}: no abort (0x{code:08X} expected)")

    def sw(self):
        return self.up(0x6041, 0, "<H")

    def nmt(self, cmd):
        self.network.send_message(0, bytes([cmd, NODE]))

    def sync(self):
        self.network.send_message(0x80, b"")

    def rpdo(self, cw, target, fmt="<Hi"):
        self.network.send_message(0x200 + NODE, struct.pack(fmt, cw, target))

    def hb_states(self, since):
        with self.lock:
            return [d[0] for t, d in self.heartbeats if t >= since]

    def wait_tpdos(self, n1, n2, timeout=1.0):
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            with self.lock:
                if len(self.tpdo[1]) >= n1 and len(self.tpdo[2]) >= n2:
                    return True
            time.sleep(0.0005)
        return False


def state_of(sw):
    if sw & 0x4F == 0x00: return "not ready to switch on"
    if sw & 0x4F == 0x40: return "switch on disabled"
    if sw & 0x6F == 0x21: return "ready to switch on"
    if sw & 0x6F == 0x23: return "switched on"
    if sw & 0x6F == 0x27: return "operation enabled"
    if sw & 0x6F == 0x07: return "quick stop active"
    if sw & 0x4F == 0x0F: return "fault reaction active"
    if sw & 0x4F == 0x08: return "fault"
    return "?"


def start_drive(desc, sock, run, *extra, status=None):
    cmd = [sys.executable, DRIVE, desc, sock, str(NODE), run, "--timeout", "120", "--quiet", *extra]
    if status:
        cmd += ["--status-file", status]
    return subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def stop_drive(p):
    p.send_signal(signal.SIGTERM)
    out, err = p.communicate(timeout=20)
    try:
        return json.loads(out), err
    except json.JSONDecodeError:
        print(err)
        return None, err


def wait_until(pred, timeout=1.0):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if pred():
            return True
        time.sleep(0.002)
    return pred()


def main():
    desc, sock, srpar_run, rotary_run = sys.argv[1:5]
    od = canopen.import_od(desc, NODE)
    network = connect_network(sock)
    peer = Peer(network)
    expected_aborts = []  # (object, code) the drive's own log must show

    def abort(what, fn, index, sub, code):
        expected_aborts.append((f"0x{index:04X}:{sub:02X}", f"0x{code:08X}"))
        peer.abort(what, fn, code)

    print("A. power-on, identity, aborts")
    booted = threading.Event()
    network.subscribe(0x700 + NODE, lambda i, d, t: booted.set() if bytes(d) == b"\x00" else None)
    drive = start_drive(desc, sock, srpar_run)
    check(booted.wait(10.0), "boot-up message (0x701: 00) at power-on")
    check(peer.up(0x1000, 0, "<I") == 0x00020192, "0x1000 device type 0x00020192")
    check(peer.up(0x1018, 1, "<I") == 0xFB, "0x1018:01 vendor 0x000000FB (maxon)")
    check(peer.up(0x1018, 2, "<I") == od[0x1018][2].value, f"0x1018:02 product 0x{od[0x1018][2].value:08X} as the file gives")
    check(peer.up(0x1018, 3, "<I") == od[0x1018][3].value, f"0x1018:03 revision 0x{od[0x1018][3].value:08X} as the file gives")
    name = peer.node.sdo.upload(0x1008, 0).decode()
    check(name == od[0x1008].value, f"0x1008 name '{name}' (segmented upload) as the file gives")
    missing = next(i for i in (0x1006, 0x1007, 0x5FFF) if i not in od)
    abort(f"read 0x{missing:04X} (not in the file)", lambda: peer.node.sdo.upload(missing, 0), missing, 0, 0x06020000)
    abort(f"write 0x{missing:04X} (not in the file)", lambda: peer.dl(missing, 0, "<I", 1000), missing, 0, 0x06020000)
    abort("read 0x1018:07 (no such sub-index)", lambda: peer.node.sdo.upload(0x1018, 7), 0x1018, 7, 0x06090011)
    abort("write 0x1000 (ro)", lambda: peer.dl(0x1000, 0, "<I", 0), 0x1000, 0, 0x06010002)
    abort("write 0x1018:01 (ro)", lambda: peer.dl(0x1018, 1, "<I", 0), 0x1018, 1, 0x06010002)
    abort("write 0x1017 (UNSIGNED16) with 4 bytes", lambda: peer.dl(0x1017, 0, "<I", 10), 0x1017, 0, 0x06070010)
    abort("write 0x30B2 (UNSIGNED16) with 4 bytes", lambda: peer.dl(0x30B2, 0, "<I", 1200), 0x30B2, 0, 0x06070010)
    hi = od[0x30B2].max
    abort(f"write 0x30B2 = {hi + 1} (HighLimit {hi})", lambda: peer.dl(0x30B2, 0, "<H", hi + 1), 0x30B2, 0, 0x06090031)
    peer.dl(0x30B2, 0, "<H", hi)
    check(peer.up(0x30B2, 0, "<H") == hi, f"write 0x30B2 = {hi} (HighLimit) accepted and read back")
    lo = od[0x6071].min
    abort(f"write 0x6071 = {lo - 1} (LowLimit {lo})", lambda: peer.dl(0x6071, 0, "<h", lo - 1), 0x6071, 0, 0x06090032)
    abort(f"write 0x6071 = {od[0x6071].max + 1} (HighLimit {od[0x6071].max})",
          lambda: peer.dl(0x6071, 0, "<h", od[0x6071].max + 1), 0x6071, 0, 0x06090031)
    abort("write 0x6099:01 = 0 (LowLimit 1)", lambda: peer.dl(0x6099, 1, "<I", 0), 0x6099, 1, 0x06090032)
    abort("write 0x60C2:01 = 101 (HighLimit 100)", lambda: peer.dl(0x60C2, 1, "<B", 101), 0x60C2, 1, 0x06090031)
    abort("write 0x6060 = 2 (vl: not in 0x6502)", lambda: peer.dl(0x6060, 0, "<b", 2), 0x6060, 0, 0x06090030)
    abort("write 0x6098 = 35 (not in 0x60E3)", lambda: peer.dl(0x6098, 0, "<b", 35), 0x6098, 0, 0x06090030)
    abort("write 0x1010:01 without the 'save' signature", lambda: peer.dl(0x1010, 1, "<I", 1), 0x1010, 1, 0x08000020)

    print("B. PDO mapping rules (CiA 301)")
    abort("map 0x1A00:01 while TPDO1 is valid (the file's 0x1800:01)", lambda: peer.dl(0x1A00, 1, "<I", 0x60410010), 0x1A00, 1, 0x06010000)
    abort("change TPDO1's COB-ID while valid", lambda: peer.dl(0x1800, 1, "<I", 0x191), 0x1800, 1, 0x06090030)
    peer.dl(0x1800, 1, "<I", 0x80000181)
    abort("map 0x1A00:01 while 0x1A00:00 != 0", lambda: peer.dl(0x1A00, 1, "<I", 0x60410010), 0x1A00, 1, 0x06010000)
    peer.dl(0x1A00, 0, "<B", 0)
    abort("map 0x1000 (not PDO-mappable in the file)", lambda: peer.dl(0x1A00, 1, "<I", 0x10000020), 0x1A00, 1, 0x06040041)
    abort("map 0x6041 with 32 bits (it has 16)", lambda: peer.dl(0x1A00, 1, "<I", 0x60410020), 0x1A00, 1, 0x06040041)
    abort("map a missing object 0x2FFF", lambda: peer.dl(0x1A00, 1, "<I", 0x2FFF0020), 0x1A00, 1, 0x06040041)
    peer.dl(0x1400, 1, "<I", 0x80000201)
    peer.dl(0x1600, 0, "<B", 0)
    abort("map 0x6041 (ro) into an RPDO", lambda: peer.dl(0x1600, 1, "<I", 0x60410010), 0x1600, 1, 0x06040041)
    for s, w in ((1, 0x60640020), (2, 0x606C0020), (3, 0x30D10220)):
        peer.dl(0x1A00, s, "<I", w)
    abort("0x1A00:00 = 3 with 96 bits", lambda: peer.dl(0x1A00, 0, "<B", 3), 0x1A00, 0, 0x06040042)
    abort("0x1800:02 = 245 (reserved)", lambda: peer.dl(0x1800, 2, "<B", 245), 0x1800, 2, 0x06090030)
    abort("0x1800:01 = 0x701 (a restricted COB-ID)", lambda: peer.dl(0x1800, 1, "<I", 0x701), 0x1800, 1, 0x06090030)
    # the master's layout (seactl EPOS backend), written the CiA 301 way
    for comm, mapping, cob, entries, tx in (
        (0x1400, 0x1600, 0x201, [0x60400010, 0x60FF0020], False),
        (0x1800, 0x1A00, 0x181, [0x60410010, 0x60640020, 0x31600110], True),
        (0x1801, 0x1A01, 0x281, [0x606C0020, 0x30D10220], True),
    ):
        peer.dl(comm, 1, "<I", 0x80000000 | cob)
        peer.dl(mapping, 0, "<B", 0)
        for k, e in enumerate(entries):
            peer.dl(mapping, k + 1, "<I", e)
        peer.dl(mapping, 0, "<B", len(entries))
        peer.dl(comm, 2, "<B", 1)
        if tx:
            peer.dl(comm, 3, "<H", 0)
        peer.dl(comm, 1, "<I", cob)
    check(True, "RPDO1 0x6040+0x60FF, TPDO1 0x6041+0x6064+0x3160:01, TPDO2 0x606C+0x30D1:02 mapped (type 1)")
    for comm, cob in ((0x1401, 0x301), (0x1402, 0x401), (0x1403, 0x501), (0x1802, 0x381), (0x1803, 0x481)):
        peer.dl(comm, 1, "<I", 0x80000000 | cob)

    print("C. heartbeat producer, NMT")
    peer.dl(0x1017, 0, "<H", 10)
    t0 = time.monotonic()
    time.sleep(0.3)
    states = peer.hb_states(t0)
    check(20 <= len(states) <= 40 and set(states) == {0x7F}, f"0x1017 = 10 ms: {len(states)} heartbeats in 0.3 s, state 0x7F")
    t0 = time.monotonic()
    peer.nmt(0x01)
    time.sleep(0.05)
    check(set(peer.hb_states(t0 + 0.015)) == {0x05}, "NMT start: heartbeat state 0x05 (operational)")

    print("D. CiA 402 state machine by SDO")
    peer.dl(0x60A9, 0, "<I", 0xFFB44700)  # 0.1 rpm
    peer.dl(0x6060, 0, "<b", 9)
    check(peer.up(0x6061, 0, "<b") == 9, "0x6060 = 9: 0x6061 shows 9 (CSV)")

    def cw(word, want, what):
        peer.dl(0x6040, 0, "<H", word)
        sw = peer.sw()
        return check(state_of(sw) == want, f"{what}: controlword 0x{word:04X} -> statusword 0x{sw:04X} ({state_of(sw)})")

    sw = peer.sw()
    check(state_of(sw) == "switch on disabled" and sw & 0x0200, f"power-on state: statusword 0x{sw:04X} (switch on disabled, remote)")
    cw(0x000F, "switch on disabled", "no transition for enable operation from switch on disabled")
    cw(0x0006, "ready to switch on", "transition 2 (shutdown)")
    cw(0x0007, "switched on", "transition 3 (switch on)")
    peer.dl(0x6040, 0, "<H", 0x000F)
    sw = peer.sw()
    check(state_of(sw) == "operation enabled" and sw & 0x0010 and sw & 0x0020,
          f"transition 4 (enable operation): statusword 0x{sw:04X}, voltage enabled (bit 4), quick stop off (bit 5)")
    cw(0x0007, "switched on", "transition 5 (disable operation)")
    cw(0x0006, "ready to switch on", "transition 6 (shutdown)")
    cw(0x0000, "switch on disabled", "transition 7 (disable voltage)")
    cw(0x0006, "ready to switch on", "transition 2")
    cw(0x000F, "operation enabled", "transitions 3+4 (switch on + enable operation from ready to switch on)")
    cw(0x0006, "ready to switch on", "transition 8 (shutdown from operation enabled)")
    cw(0x0007, "switched on", "transition 3")
    cw(0x0000, "switch on disabled", "transition 10 (disable voltage from switched on)")
    cw(0x0006, "ready to switch on", "transition 2")
    cw(0x000F, "operation enabled", "transitions 3+4")
    cw(0x0000, "switch on disabled", "transition 9 (disable voltage from operation enabled)")
    peer.dl(0x605A, 0, "<h", 6)
    for w in (0x0006, 0x000F):
        peer.dl(0x6040, 0, "<H", w)
    peer.dl(0x6040, 0, "<H", 0x0002)
    sw = peer.sw()
    check(state_of(sw) == "quick stop active" and not sw & 0x0020 and sw & 0x0010,
          f"transition 11 (quick stop, 0x605A = 6): statusword 0x{sw:04X}, bit 5 clear, power stage on")
    cw(0x0006, "quick stop active", "no transition for shutdown from quick stop active")
    time.sleep(0.05)
    sw = peer.sw()
    check(state_of(sw) == "quick stop active" and sw & 0x0400, f"0x605A = 6: stays in quick stop active at standstill, target reached (0x{sw:04X})")
    cw(0x000F, "operation enabled", "transition 16 (enable operation from quick stop active, 0x605A = 6)")
    cw(0x0002, "quick stop active", "transition 11")
    cw(0x0000, "switch on disabled", "transition 12 (disable voltage from quick stop active)")
    peer.dl(0x605A, 0, "<h", 2)
    for w in (0x0006, 0x000F, 0x0002):
        peer.dl(0x6040, 0, "<H", w)
    check(wait_until(lambda: state_of(peer.sw()) == "switch on disabled", 0.5),
          "0x605A = 2: quick stop ramp, then switch on disabled by itself (transition 12)")
    peer.dl(0x605A, 0, "<h", 6)
    cw(0x0006, "ready to switch on", "transition 2")
    cw(0x0007, "switched on", "transition 3")
    cw(0x0002, "switch on disabled", "transition 10 (quick stop from switched on)")
    cw(0x0086, "switch on disabled", "no transition with bit 7 set outside fault")

    print("E. heartbeat consumer, 0x6007 = 1: fault, EMCY 0x8130, 0x1029; fault reset")
    peer.dl(0x6007, 0, "<h", 1)
    peer.dl(0x1016, 1, "<I", (MASTER << 16) | 50)
    abort("a second consumer entry for the same node", lambda: peer.dl(0x1016, 2, "<I", (MASTER << 16) | 80), 0x1016, 2, 0x06040043)
    for w in (0x0006, 0x000F):
        peer.dl(0x6040, 0, "<H", w)
    n_emcy = len(peer.emcy)
    t0 = time.monotonic()
    network.send_message(0x700 + MASTER, b"\x05")  # one heartbeat, then silence
    check(wait_until(lambda: 0x8130 in peer.emcy[n_emcy:], 1.0), "EMCY 0x8130 (heartbeat error) after 0x1016:01 = 50 ms of silence")
    fired = time.monotonic() - t0
    check(0.045 <= fired <= 0.2, f"the consumer fired {fired * 1e3:.0f} ms after the heartbeat (50 ms)")
    sw = peer.sw()
    check(state_of(sw) in ("fault reaction active", "fault"), f"0x6007 = 1: fault reaction active or fault (statusword 0x{sw:04X})")
    check(wait_until(lambda: state_of(peer.sw()) == "fault", 0.5), f"fault reaction (0x605E) done: fault (statusword 0x{peer.sw():04X})")
    check(peer.up(0x603F, 0, "<H") == 0x8130, "0x603F = 0x8130")
    check(peer.up(0x1001, 0, "<B") & 0x10, "0x1001 communication error bit")
    t0 = time.monotonic()
    time.sleep(0.05)
    check(set(peer.hb_states(t0)) == {0x7F}, "0x1029:01 = 0: the drive went pre-operational by itself")
    cw(0x0006, "fault", "no transition for shutdown in fault")
    peer.dl(0x1016, 1, "<I", 0)
    n_emcy = len(peer.emcy)
    cw(0x0080, "switch on disabled", "transition 15 (fault reset: bit 7 rising)")
    check(wait_until(lambda: 0x0000 in peer.emcy[n_emcy:], 0.5), "EMCY 0x0000 (error reset) at the fault reset")
    check(peer.up(0x603F, 0, "<H") == 0, "0x603F cleared")
    peer.nmt(0x01)

    print("F. PDOs: RPDO applied at the next SYNC, TPDOs on every SYNC, CSV")
    peer.dl(0x6007, 0, "<h", 3)
    for w in (0x0006, 0x0007):
        peer.dl(0x6040, 0, "<H", w)
    time.sleep(0.05)
    with peer.lock:
        peer.tpdo[1].clear(); peer.tpdo[2].clear()
    peer.rpdo(0x000F, 480)  # 48 rpm = 5.0 rad/s
    time.sleep(0.05)
    check(peer.up(0x60FF, 0, "<i") == 0 and state_of(peer.sw()) == "switched on",
          "an RPDO (type 1) is not applied before the SYNC (0x60FF and the state unchanged)")
    peer.sync()
    check(peer.wait_tpdos(1, 1), "the SYNC's TPDO1 and TPDO2 arrive")
    check(peer.up(0x60FF, 0, "<i") == 480, "applied at the SYNC: 0x60FF = 480 (0.1 rpm)")
    sw1 = struct.unpack_from("<H", peer.tpdo[1][0], 0)[0]
    check(state_of(sw1) == "operation enabled" and sw1 & 0x1000,
          f"TPDO1 of that SYNC: statusword 0x{sw1:04X} (operation enabled, bit 12 follows the command)")
    n = 300
    for k in range(n):
        peer.rpdo(0x000F, 480)
        peer.sync()
        peer.wait_tpdos(k + 2, k + 2, 0.2)
    check(len(peer.tpdo[1]) == n + 1 and len(peer.tpdo[2]) == n + 1,
          f"{n + 1} SYNCs: {len(peer.tpdo[1])} TPDO1, {len(peer.tpdo[2])} TPDO2 (one each per SYNC)")
    vel = [struct.unpack_from("<i", d, 0)[0] * 0.1 * 2 * 3.141592653589793 / 60 for d in peer.tpdo[2][-100:]]
    mean = sum(vel) / len(vel)
    check(abs(mean - 5.03) < 0.5, f"velocity actual follows 5.03 rad/s: {mean:.2f} rad/s over the last 100 samples")
    pos = [struct.unpack_from("<i", d, 2)[0] for d in peer.tpdo[1]]
    check(pos[-1] - pos[0] > 400, f"position actual counts on ({pos[0]} -> {pos[-1]} inc)")
    mv = struct.unpack_from("<h", peer.tpdo[1][-1], 6)[0]
    check(1201 < mv < 5000, f"the spring potentiometer reads {mv} mV (compressed by the motor; 1201 mV at rest)")
    cur = struct.unpack_from("<i", peer.tpdo[2][-1], 4)[0]
    check(cur > 0, f"current actual {cur} mA (holding the spring)")
    peer.rpdo(0x000F, 0)
    for _ in range(100):
        peer.rpdo(0x000F, -480)
        peer.sync()
    time.sleep(0.05)

    print("G. homing mode 6: method 37 (actual position), another method's error")
    for w in (0x0007,):
        peer.dl(0x6040, 0, "<H", w)
    peer.dl(0x6098, 0, "<b", 37)
    peer.dl(0x30B0, 0, "<i", 12345)
    peer.dl(0x6060, 0, "<b", 6)
    peer.dl(0x6040, 0, "<H", 0x000F)
    with peer.lock:
        peer.tpdo[1].clear(); peer.tpdo[2].clear()
    peer.rpdo(0x001F, 0)
    peer.sync()
    peer.wait_tpdos(1, 1)
    sw1, pos1 = struct.unpack_from("<Hi", peer.tpdo[1][0], 0)
    check(sw1 & 0x1400 == 0x1400 and not sw1 & 0x2000, f"homing attained: statusword 0x{sw1:04X} (bits 12 and 10)")
    check(pos1 == 12345, f"position actual = home position 0x30B0 = 12345 ({pos1})")
    peer.rpdo(0x010F, 0)
    peer.sync()
    peer.dl(0x6040, 0, "<H", 0x0007)
    peer.dl(0x6098, 0, "<b", 33)
    peer.dl(0x6040, 0, "<H", 0x000F)
    peer.rpdo(0x001F, 0)
    peer.sync()
    time.sleep(0.05)
    sw = peer.sw()
    check(sw & 0x2000, f"method 33 (not simulated): homing error, statusword 0x{sw:04X} (bit 13)")
    peer.dl(0x6040, 0, "<H", 0x0007)

    print("H. profile velocity mode: 0x60FF ramped at 0x6083")
    peer.dl(0x6060, 0, "<b", 3)
    peer.dl(0x6083, 0, "<I", 1000)  # rpm/s
    peer.dl(0x6040, 0, "<H", 0x000F)
    demand = []
    for k in range(100):
        peer.rpdo(0x000F, 6000)  # 600 rpm
        peer.sync()
        time.sleep(0.0003)
        if k in (49, 99):
            time.sleep(0.005)
            demand.append(peer.up(0x606B, 0, "<i"))
    # (the profile starts at the actual velocity, which the relaxing spring makes non-zero)
    check(demand[1] - demand[0] == 500,
          f"50 SYNCs at 1000 rpm/s: the velocity demand 0x606B rose by {demand[1] - demand[0]} (0.1 rpm; 500), to {demand[1]}")

    print("I. heartbeat consumer, 0x6007 = 3: quick stop")
    peer.dl(0x1016, 1, "<I", (MASTER << 16) | 50)
    network.send_message(0x700 + MASTER, b"\x05")
    n_emcy = len(peer.emcy)
    check(wait_until(lambda: 0x8130 in peer.emcy[n_emcy:] and state_of(peer.sw()) == "quick stop active", 1.0),
          "no heartbeat for 50 ms: EMCY 0x8130 and quick stop active (0x6007 = 3)")
    check(wait_until(lambda: peer.sw() & 0x0400, 1.0), "the quick stop reaches standstill on its own (bit 10)")
    peer.dl(0x1016, 1, "<I", 0)
    peer.dl(0x6040, 0, "<H", 0x0000)

    print("J. NMT reset node: the counter restarts, parameters from the file")
    before = peer.up(0x6064, 0, "<i")
    booted.clear()
    peer.nmt(0x81)
    check(booted.wait(1.0), "boot-up after NMT reset node")
    after = peer.up(0x6064, 0, "<i")
    # (the spring the test wound up relaxes through the coasting motor meanwhile: a few counts)
    check(before > 12000 and abs(after) < 100, f"position actual restarted at 0 ({before} -> {after} inc)")
    check(peer.up(0x1017, 0, "<H") == od[0x1017].value, f"0x1017 back to the file's {od[0x1017].value}")
    check(state_of(peer.sw()) == "switch on disabled", "switch on disabled")

    summary, err = stop_drive(drive)
    print("K. the drive's own summary")
    if check(summary is not None, "JSON summary on SIGTERM"):
        logged = [(a["object"], a["abort"]) for a in summary["sdo"]["abort_list"]]
        missing_log = [a for a in expected_aborts if a not in logged]
        check(not missing_log, f"every abort in its log with object and code ({len(logged)} logged, "
                               f"{len(expected_aborts)} provoked){': missing ' + str(missing_log) if missing_log else ''}")
        check(summary["emcy"]["count"] == len(peer.emcy), f"EMCY count {summary['emcy']['count']} = {len(peer.emcy)} seen on the bus ({summary['emcy']['codes']})")
        own = summary["own_nmt_changes"]
        check(len(own) == 2 and all(o["to"] == "PRE-OPERATIONAL" for o in own), f"{len(own)} NMT changes by the drive itself (two heartbeat losses)")
        check(summary["sync"]["count"] == 1 + 300 + 100 + 3 + 100, f"SYNC count {summary['sync']['count']}, p50 {summary['sync']['interval_us_p50']} us")
        check({3, 6, 9} <= set(summary["modes_seen"]), f"modes seen {summary['modes_seen']}")
        check(summary["homing"]["method"] == 33 and summary["homing"]["result"] == "error", f"last homing {summary['homing']}")
        check(len(summary["sessions"]) == 2, f"{len(summary['sessions'])} sessions (power-on, reset node)")

    print("L. the rotary joint in CST")
    booted.clear()
    drive = start_drive(desc, sock, rotary_run)
    check(booted.wait(10.0), "boot-up")
    rated = peer.up(0x6076, 0, "<I")
    check(rated == 200000, f"0x6076 = {rated} (uN m: joint1.yaml's 0.2 N m motor, as EPOS Studio stores it)")
    for comm, mapping, cob, entries in (
        (0x1400, 0x1600, 0x201, [0x60400010, 0x60710010]),
        (0x1800, 0x1A00, 0x181, [0x60410010, 0x60640020, 0x60770010]),
        (0x1801, 0x1A01, 0x281, [0x60E40220, 0x606C0020]),
    ):
        peer.dl(comm, 1, "<I", 0x80000000 | cob)
        peer.dl(mapping, 0, "<B", 0)
        for k, e in enumerate(entries):
            peer.dl(mapping, k + 1, "<I", e)
        peer.dl(mapping, 0, "<B", len(entries))
        peer.dl(comm, 2, "<B", 1)
        peer.dl(comm, 1, "<I", cob)
    peer.dl(0x6060, 0, "<b", 10)
    peer.nmt(0x01)
    for w in (0x0006, 0x0007, 0x000F):
        peer.dl(0x6040, 0, "<H", w)
    with peer.lock:
        peer.tpdo[1].clear(); peer.tpdo[2].clear()
    for k in range(500):
        peer.rpdo(0x000F, 500, "<Hh")  # 50 % of 0.2 N m x 100 = 10 N m at theta
        peer.sync()
        peer.wait_tpdos(k + 1, k + 1, 0.2)
    sw1, theta, tq = struct.unpack_from("<Hih", peer.tpdo[1][-1], 0)
    link, _ = struct.unpack_from("<ii", peer.tpdo[2][-1], 0)
    check(tq == 500, f"torque actual 0x6077 = {tq} per mille")
    check(theta > 0 and link > 0, f"0.5 s at 10 N m: theta {theta} inc, link 0x60E4:02 {link} inc")
    peer.rpdo(0x0002, 0, "<Hh")
    peer.sync()
    time.sleep(0.02)
    sw = peer.sw()
    check(state_of(sw) == "quick stop active", f"quick stop in CST: 0x{sw:04X}")
    summary, err = stop_drive(drive)
    check(summary is not None and summary["plant"]["plant"] == "rotary", "rotary plant summary")

    print("M. --initial-state: as a crashed master left the drive, kept through reset communication")
    want = {"fault": "fault", "quick-stop-active": "quick stop active", "switched-on": "switched on",
            "operation-enabled": "operation enabled", "switch-on-disabled": "switch on disabled",
            "ready-to-switch-on": "ready to switch on"}
    for name, state in want.items():
        booted.clear()
        t0 = time.monotonic()
        drive = start_drive(desc, sock, srpar_run, "--initial-state", name)
        check(wait_until(lambda: set(peer.hb_states(t0)) == {0x05}, 10.0) and not booted.is_set(),
              f"{name}: heartbeat 'operational', no boot-up at start")
        sw = peer.sw()
        ok = state_of(sw) == state
        if name == "fault":
            ok = ok and peer.up(0x603F, 0, "<H") == 0x8130
        check(ok, f"{name}: statusword 0x{sw:04X} ({state_of(sw)})")
        peer.nmt(0x82)
        check(booted.wait(1.0), f"{name}: boot-up after NMT reset communication")
        sw = peer.sw()
        check(state_of(sw) == state, f"{name}: still {state_of(sw)} after reset communication (0x{sw:04X})")
        summary, err = stop_drive(drive)
        check(summary is not None and summary["cia402_state"] == state, f"{name}: summary state {summary and summary['cia402_state']}")
    network.disconnect()
    print("PASS" if not failures else f"FAILED: {len(failures)} checks")
    return 0 if not failures else 1


if __name__ == "__main__":
    sys.exit(main())
