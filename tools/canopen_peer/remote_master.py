"""python-canopen's RemoteNode as the master of `seactl virtual-epos`: an independent CANopen
peer checks the virtual drive. Boot (NMT reset communication, boot-up), identity and an abort
for a missing object by SDO (expedited and segmented), PDO mapping by SDO, enable by the CiA 402
sequence, SECONDS of 1 kHz SYNC + RPDO/TPDO exchange, quick stop, disable. Exit 0 on success.
usage: remote_master.py HUB_SOCKET NODE_ID SECONDS"""
import struct
import sys
import threading
import time

import canopen

from unix_hub_bus import connect_network

MASTER_ID = 126


def main():
    path, node_id, seconds = sys.argv[1], int(sys.argv[2]), float(sys.argv[3])
    network = connect_network(path)
    node = canopen.RemoteNode(node_id, canopen.ObjectDictionary())
    network.add_node(node)
    failures = []

    def check(ok, what):
        print(("  ok   " if ok else "  FAIL ") + what)
        if not ok:
            failures.append(what)

    u32 = lambda i, s: struct.unpack("<I", node.sdo.upload(i, s))[0]
    dl = lambda i, s, fmt, v: node.sdo.download(i, s, struct.pack(fmt, v))

    # The boot-up may come within microseconds of the command: listen before sending it.
    booted = threading.Event()
    network.subscribe(0x700 + node_id, lambda i, d, t: booted.set() if d[:1] == b"\x00" else None)
    node.nmt.send_command(0x82)  # reset communication
    check(booted.wait(2.0), "boot-up message after NMT reset communication")
    check(u32(0x1000, 0) == 0x00020192, "device type 0x00020192 (CiA 402 drive)")
    check(u32(0x1018, 1) == 0x000000FB, "vendor ID 0x000000FB (maxon)")
    name = node.sdo.upload(0x1008, 0).decode()
    check("EPOS4" in name, f"device name by segmented upload: '{name}'")
    try:
        node.sdo.upload(0x2FFF, 0)
        check(False, "SDO abort for a missing object")
    except canopen.SdoAbortedError as e:
        check(e.code == 0x06020000, f"SDO abort 0x{e.code:08X} for object 0x2FFF (0x06020000)")

    # Heartbeats, mode, units; the PDO layout of seactl's EPOS backend, written the CiA 301 way.
    dl(0x1017, 0, "<H", 10)
    dl(0x1016, 1, "<I", (MASTER_ID << 16) | 200)
    dl(0x6007, 0, "<h", 3)
    dl(0x60A9, 0, "<I", 0xFDB44700)  # 0.001 rpm
    dl(0x6060, 0, "<b", 9)
    check(struct.unpack("<b", node.sdo.upload(0x6061, 0))[0] == 9, "mode display 9 (CSV)")
    for comm, mapping, cob, entries in (
        (0x1400, 0x1600, 0x200 + node_id, [0x60400010, 0x60FF0020]),
        (0x1800, 0x1A00, 0x180 + node_id, [0x60410010, 0x60640020, 0x31600110]),
        (0x1801, 0x1A01, 0x280 + node_id, [0x606C0020, 0x30D10220]),
    ):
        dl(comm, 1, "<I", 0x80000000 | cob)
        dl(mapping, 0, "<B", 0)
        for k, e in enumerate(entries):
            dl(mapping, k + 1, "<I", e)
        dl(mapping, 0, "<B", len(entries))
        dl(comm, 2, "<B", 1)
        dl(comm, 1, "<I", cob)
    try:
        dl(0x1A00, 1, "<I", 0x60410010)
        check(False, "mapping a valid PDO is refused")
    except canopen.SdoAbortedError as e:
        check(True, f"mapping a valid PDO is refused (abort 0x{e.code:08X})")
    for word, want in ((0x0006, 0x21), (0x0007, 0x23)):
        dl(0x6040, 0, "<H", word)
        sw = struct.unpack("<H", node.sdo.upload(0x6041, 0))[0]
        check(sw & 0x6F == want, f"controlword 0x{word:04X} -> statusword 0x{sw:04X}")

    received = {"tpdo1": 0, "tpdo2": 0, "sw": 0, "vel": 0}
    lock = threading.Lock()

    def on_tpdo1(can_id, data, ts):
        with lock:
            received["tpdo1"] += 1
            received["sw"] = struct.unpack_from("<H", data, 0)[0]

    def on_tpdo2(can_id, data, ts):
        with lock:
            received["tpdo2"] += 1
            received["vel"] = struct.unpack_from("<i", data, 0)[0]

    network.subscribe(0x180 + node_id, on_tpdo1)
    network.subscribe(0x280 + node_id, on_tpdo2)
    node.nmt.state = "OPERATIONAL"

    target = 20.0 * 60 / (2 * 3.141592653589793) * 1000  # 20 rad/s in 0.001 rpm
    period = 1e-3
    syncs = 0
    phase_end = {"enable": seconds, "quick stop": seconds + 0.3, "disable": seconds + 0.4}
    t0 = time.perf_counter()
    next_t = t0
    word = 0x000F
    snapshots = {}
    for phase in ("enable", "quick stop", "disable"):
        word = {"enable": 0x000F, "quick stop": 0x0002, "disable": 0x0000}[phase]
        while time.perf_counter() - t0 < phase_end[phase]:
            cmd = int(target) if phase == "enable" else 0
            network.send_message(0x200 + node_id, struct.pack("<Hi", word, cmd))
            network.send_message(0x80, b"")
            syncs += 1
            if syncs % 10 == 0:
                network.send_message(0x700 + MASTER_ID, b"\x05")
            next_t += period
            delay = next_t - time.perf_counter()
            if delay > 0:
                time.sleep(delay)
        time.sleep(0.01)
        with lock:
            snapshots[phase] = dict(received)
    rate = snapshots["enable"]["tpdo1"] / seconds
    check(snapshots["enable"]["sw"] & 0x6F == 0x27, "operation enabled (statusword 0x%04X)" % snapshots["enable"]["sw"])
    vel = snapshots["enable"]["vel"] / 1000 * 2 * 3.141592653589793 / 60
    check(abs(vel - 20.0) < 2.0, f"velocity actual {vel:.2f} rad/s follows the 20 rad/s target")
    check(snapshots["disable"]["tpdo1"] >= 0.99 * syncs and snapshots["disable"]["tpdo2"] >= 0.99 * syncs,
          f"{syncs} SYNCs ({rate:.0f} per s): {snapshots['disable']['tpdo1']} TPDO1, {snapshots['disable']['tpdo2']} TPDO2")
    check(snapshots["quick stop"]["sw"] & 0x6F == 0x07, "quick stop active (statusword 0x%04X)" % snapshots["quick stop"]["sw"])
    qvel = snapshots["quick stop"]["vel"] / 1000 * 2 * 3.141592653589793 / 60
    check(abs(qvel) < 1.0, f"at standstill after the quick stop ({qvel:.3f} rad/s)")
    check(snapshots["disable"]["sw"] & 0x4F == 0x40, "switch on disabled (statusword 0x%04X)" % snapshots["disable"]["sw"])
    dl(0x1016, 1, "<I", 0)
    node.nmt.state = "PRE-OPERATIONAL"
    network.disconnect()
    print("PASS" if not failures else f"FAILED: {len(failures)} checks")
    return 0 if not failures else 1


if __name__ == "__main__":
    sys.exit(main())
