#!/usr/bin/env python3
"""Live view of a running seactl: the last 10 s of force, reference, angle, mode and current.

usage: live_view.py [--url udpm://239.255.76.67:7667?ttl=0 | --file LOG] [--window 10]
                    [--rate 10] [--headless --out FRAME.png [--frames N]] [--lcm-python-dir DIR]

A separate process: it never slows the loop, which publishes its samples through a lossless
ring to its own telemetry thread (a slow or absent viewer only costs network packets).
Two sources:
  --url udpm://GROUP:PORT   LCM's UDP multicast (what `telemetry.url: udpm://...` publishes);
                            decoded here with the standard library (LCM's short-message
                            format, "LC02"), so the `lcm` Python module is not needed. Inside a
                            network namespace, run it there (ip netns exec NS live_view.py ...).
  --file LOG                an LCM log being written (file://LOG?mode=w): tailed as it grows.
The figure redraws at --rate Hz (default 10) from what has arrived. --headless draws with the
Agg backend into --out instead of a window, one frame per period, and stops after --frames
frames (or, with --file, at the end of the log once nothing more arrives for --idle s); it
prints how many frames it drew and their rate, which is how it is tested without a display.
"""

from __future__ import annotations

import argparse
import collections
import os
import socket
import struct
import sys
import time
from urllib.parse import parse_qs, urlparse

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from decode_log import HEADER, SYNC, load_types  # noqa: E402

LCM_SHORT = 0x4C433032  # "LC02": one datagram, one message
LCM_FRAGMENT = 0x4C433033  # "LC03": a fragment of a large message (cycle samples never are)
MODE_NAMES = {1: "fixed", 2: "resistive", 3: "passive"}


class Window:
    """The samples of the last `seconds`, by their own time stamps (the loop's clock)."""

    def __init__(self, seconds: float):
        self.seconds = seconds
        self.rows: collections.deque = collections.deque()
        self.received = 0

    def add(self, s) -> None:
        self.rows.append(s)
        self.received += 1
        newest = s.time_ns
        while self.rows and newest - self.rows[0].time_ns > self.seconds * 1e9:
            self.rows.popleft()


class UdpmSource:
    """LCM over UDP multicast, non-blocking: poll() returns whatever datagrams are waiting."""

    def __init__(self, url: str, types):
        u = urlparse(url)
        if u.scheme != "udpm":
            raise SystemExit(f"live_view.py: --url: expected udpm://GROUP:PORT, got '{url}'")
        group, port = u.hostname or "239.255.76.67", u.port or 7667
        q = parse_qs(u.query)
        self.types = types
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM, socket.IPPROTO_UDP)
        self.sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        if hasattr(socket, "SO_REUSEPORT"):
            self.sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEPORT, 1)
        self.sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF,
                             int(q.get("recv_buf_size", ["4194304"])[0]))
        self.sock.bind(("", port))
        mreq = struct.pack("4s4s", socket.inet_aton(group), socket.inet_aton("0.0.0.0"))
        self.sock.setsockopt(socket.IPPROTO_IP, socket.IP_ADD_MEMBERSHIP, mreq)
        self.sock.setblocking(False)
        self.fragments = 0

    def poll(self):
        out = []
        while True:
            try:
                data = self.sock.recv(65536)
            except BlockingIOError:
                return out
            if len(data) < 8:
                continue
            magic, _seq = struct.unpack_from(">II", data, 0)
            if magic == LCM_FRAGMENT:
                self.fragments += 1
                continue
            if magic != LCM_SHORT:
                continue
            end = data.find(b"\0", 8)
            if end < 0:
                continue
            msg = decode(self.types, data[end + 1:])
            if msg is not None:
                out.append(msg)


class FileSource:
    """An LCM log being written: reads what was appended since the last poll, keeps a partial
    last event for the next one."""

    def __init__(self, path: str, types):
        self.path, self.types = path, types
        self.f = None
        self.buf = b""

    def poll(self):
        if self.f is None:
            if not os.path.exists(self.path):
                return []
            self.f = open(self.path, "rb")
        self.buf += self.f.read()
        out, pos, n = [], 0, len(self.buf)
        while n - pos >= HEADER.size:
            sync, _num, _ts, clen, dlen = HEADER.unpack_from(self.buf, pos)
            if sync != SYNC:
                nxt = self.buf.find(struct.pack(">I", SYNC), pos + 1)
                pos = nxt if nxt >= 0 else n
                continue
            end = pos + HEADER.size + clen + dlen
            if end > n:
                break
            msg = decode(self.types, self.buf[pos + HEADER.size + clen:end])
            if msg is not None:
                out.append(msg)
            pos = end
        self.buf = self.buf[pos:]
        return out


def decode(types, data: bytes):
    hit = types.get(data[:8])
    if hit is None or hit[0] != "sample":
        return None
    try:
        return hit[1].decode(data)
    except (ValueError, struct.error):
        return None


class View:
    """Four panels: force and reference; angle and desired angle; mode; motor current."""

    def __init__(self, plt, window_s: float, title: str):
        self.fig, ax = plt.subplots(4, 1, sharex=True, figsize=(10, 8), constrained_layout=True)
        self.ax = ax
        (self.f_ref,) = ax[0].plot([], [], label="F_d (reference)", lw=1.2)
        (self.f_s,) = ax[0].plot([], [], label="F_s (measured)", lw=0.8)
        ax[0].set_ylabel("force [N]")
        (self.a_des,) = ax[1].plot([], [], label="desired", lw=1.2)
        (self.a_meas,) = ax[1].plot([], [], label="measured", lw=0.8)
        ax[1].set_ylabel("angle [rad]")
        (self.mode,) = ax[2].plot([], [], drawstyle="steps-post", color="tab:green",
                                  label="mode (1 fixed, 2 resistive, 3 passive)")
        ax[2].set_ylim(0.5, 3.5)
        ax[2].set_yticks([1, 2, 3])
        ax[2].set_ylabel("mode")
        (self.cur,) = ax[3].plot([], [], color="tab:red", lw=0.8, label="motor current")
        ax[3].set_ylabel("current [A]")
        ax[3].set_xlabel(f"time [s] (last {window_s:g} s)")
        for a in ax:
            a.grid(True, alpha=0.3)
            a.legend(loc="upper left", fontsize=8)
        self.title = title
        self.window_s = window_s

    def update(self, w: Window, status: str) -> None:
        rows = list(w.rows)
        if rows:
            t0 = rows[0].time_ns
            t = [(r.time_ns - t0) * 1e-9 for r in rows]
            col = lambda n: [getattr(r, n) for r in rows]  # noqa: E731
            self.f_ref.set_data(t, col("force_reference"))
            self.f_s.set_data(t, col("spring_force"))
            self.a_des.set_data(t, col("desired_angle"))
            self.a_meas.set_data(t, col("ankle_angle"))
            self.mode.set_data(t, col("mode"))
            self.cur.set_data(t, col("motor_current"))
            for a in (self.ax[0], self.ax[1], self.ax[3]):
                a.relim()
                a.autoscale_view(scalex=False)
            self.ax[0].set_xlim(0.0, max(self.window_s, t[-1]))
            last = rows[-1]
            status = (f"cycle {last.cycle}, t {last.time_ns * 1e-9:.1f} s, mode "
                      f"{MODE_NAMES.get(last.mode, last.mode)}, {status}")
        self.fig.suptitle(f"{self.title}: {status}", fontsize=10)


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    src = p.add_mutually_exclusive_group()
    src.add_argument("--url", default=None, help="udpm://GROUP:PORT (default LCM's)")
    src.add_argument("--file", help="an LCM log being written")
    p.add_argument("--window", type=float, default=10.0, help="seconds shown (default 10)")
    p.add_argument("--rate", type=float, default=10.0, help="redraws per second (default 10)")
    p.add_argument("--headless", action="store_true", help="draw into --out (Agg), no window")
    p.add_argument("--out", default="live_view.png")
    p.add_argument("--frames", type=int, default=0, help="headless: stop after N frames")
    p.add_argument("--idle", type=float, default=1.0,
                   help="headless --file: stop when nothing arrived for this long [s]")
    p.add_argument("--lcm-python-dir")
    a = p.parse_args()
    if a.rate <= 0 or a.window <= 0:
        print("live_view.py: --rate and --window must be positive", file=sys.stderr)
        return 2
    types = load_types(a.lcm_python_dir)
    source = (FileSource(a.file, types) if a.file
              else UdpmSource(a.url or "udpm://239.255.76.67:7667?ttl=0", types))
    import matplotlib  # noqa: PLC0415

    if a.headless:
        matplotlib.use("Agg")
    import matplotlib.pyplot as plt  # noqa: PLC0415

    w = Window(a.window)
    view = View(plt, a.window, a.file or a.url or "udpm")
    period = 1.0 / a.rate
    frames, start, last_data = 0, time.monotonic(), time.monotonic()
    if not a.headless:
        plt.ion()
        plt.show()
    next_frame = time.monotonic()
    while True:
        got = source.poll()
        for s in got:
            w.add(s)
        now = time.monotonic()
        if got:
            last_data = now
        view.update(w, f"{w.received} samples received")
        if a.headless:
            view.fig.savefig(a.out, dpi=80)
        else:
            if not plt.fignum_exists(view.fig.number):
                break
            view.fig.canvas.draw_idle()
            view.fig.canvas.flush_events()
        frames += 1
        if a.headless and a.frames and frames >= a.frames:
            break
        if a.headless and a.file and not got and now - last_data > a.idle:
            break
        next_frame += period
        time.sleep(max(0.0, next_frame - time.monotonic()))
        if next_frame < time.monotonic() - period:
            next_frame = time.monotonic()  # fell behind: do not try to catch up
    elapsed = time.monotonic() - start
    print(f"live_view.py: {frames} frames in {elapsed:.2f} s ({frames / elapsed:.1f} Hz), "
          f"{w.received} samples, {len(w.rows)} in the last {a.window:g} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
