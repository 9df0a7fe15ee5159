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
Agg backend instead of a window, one frame per period, writes the last frame to --out (800 x
640 pixels) and stops after --frames frames (or, with --file, once nothing more arrived for
--idle s); it prints how many frames it drew and their rate, which is how it is tested without
a display. Each line is drawn from at most 1,000 points (a min/max envelope of the window), so
a redraw costs the same at any loop rate.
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
from decode_log import HEADER, SYNC, load_types, require  # noqa: E402

LCM_SHORT = 0x4C433032  # "LC02": one datagram, one message
LCM_FRAGMENT = 0x4C433033  # "LC03": a fragment of a large message (cycle samples never are)
MODE_NAMES = {1: "fixed", 2: "resistive", 3: "passive"}
FIGSIZE, DPI = (10, 8), 80  # 800 x 640 pixels
BUCKETS = 500  # min/max pairs per line: 1,000 points across ~700 pixels of axis


COLUMNS = ("time_ns", "force_reference", "spring_force", "desired_angle", "ankle_angle",
           "motor_current", "mode", "cycle", "command")
RIG_ROTARY = 2  # cycle_sample_t.rig: 1 SRPAR, 2 rotary joint


class Window:
    """The samples of the last `seconds`, by their own time stamps (the loop's clock): one numpy
    block (rows of COLUMNS) per poll, whole blocks dropped once older than the window, so a
    frame costs one concatenation, not a conversion of 10,000 messages."""

    def __init__(self, seconds: float):
        self.seconds = seconds
        self.blocks: collections.deque = collections.deque()
        self.received = 0

    def add_all(self, msgs) -> None:
        np = require("numpy", "python3-numpy", "numpy")

        if not msgs:
            return
        self.blocks.append(np.array([[getattr(m, c) for c in COLUMNS] for m in msgs],
                                    dtype=float))
        self.received += len(msgs)
        newest = self.blocks[-1][-1, 0]
        while len(self.blocks) > 1 and newest - self.blocks[0][-1, 0] > self.seconds * 1e9:
            self.blocks.popleft()

    def rows(self):
        """The window as one array (None when empty)."""
        np = require("numpy", "python3-numpy", "numpy")

        if not self.blocks:
            return None
        a = np.concatenate(self.blocks) if len(self.blocks) > 1 else self.blocks[0]
        return a[a[:, 0] >= a[-1, 0] - self.seconds * 1e9]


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


def envelope(t, cols, buckets: int):
    """At most 2 * buckets points per line: each bucket's min and max, so a chattering signal
    still shows its full band while a redraw costs the same whatever the sample rate (a 1 kHz
    loop gives 10,000 samples in 10 s; a screen is ~1,000 pixels wide). t and cols: numpy."""
    import numpy as np  # noqa: PLC0415

    n = len(t)
    if n <= 2 * buckets:
        return t, cols
    size = n // buckets
    m = size * buckets  # the newest n - m (< size) samples are appended as they are
    tb = t[:m].reshape(buckets, size)
    te = np.concatenate([np.stack([tb[:, 0], tb[:, -1]], axis=1).ravel(), t[m:]])
    out = []
    for c in cols:
        cb = c[:m].reshape(buckets, size)
        out.append(np.concatenate([np.stack([cb.min(axis=1), cb.max(axis=1)], axis=1).ravel(),
                                   c[m:]]))
    return te, out


class View:
    """Four panels. SRPAR: force and reference; ankle angle and desired angle; mode; motor
    current. Rotary joint: spring torque and the torque command; link angle and desired angle;
    position error; motor current.

    The time axis is fixed (the last `window_s` seconds, 0 = newest) and each panel's y-range
    only grows, or shrinks when the data fill less than a fifth of it, so most frames redraw
    just the lines over a saved background (blitting): the axes, ticks and legends are drawn
    again only when a range changes."""

    def __init__(self, plt, window_s: float, title: str, rig: int = 1):
        self.fig, ax = plt.subplots(4, 1, sharex=True, figsize=FIGSIZE, dpi=DPI,
                                    constrained_layout=True)
        self.ax = ax
        self.rotary = rig == RIG_ROTARY
        if self.rotary:
            (self.f_ref,) = ax[0].plot([], [], label="torque command", lw=0.8)
            (self.f_s,) = ax[0].plot([], [], label="spring torque (measured)", lw=0.8)
            ax[0].set_ylabel("torque [N m]")
            (self.a_des,) = ax[1].plot([], [], label="desired q_d", lw=1.2)
            (self.a_meas,) = ax[1].plot([], [], label="link q (measured)", lw=0.8)
            ax[1].set_ylabel("link angle [rad]")
            (self.mode,) = ax[2].plot([], [], color="tab:green", lw=0.8,
                                      label="position error q_d - q")
            ax[2].set_ylabel("error [mrad]")
        else:
            (self.f_ref,) = ax[0].plot([], [], label="F_d (reference)", lw=1.2)
            (self.f_s,) = ax[0].plot([], [], label="F_s (measured)", lw=0.8)
            ax[0].set_ylabel("force [N]")
            (self.a_des,) = ax[1].plot([], [], label="desired", lw=1.2)
            (self.a_meas,) = ax[1].plot([], [], label="measured", lw=0.8)
            ax[1].set_ylabel("ankle angle [rad]")
            (self.mode,) = ax[2].plot([], [], drawstyle="steps-post", color="tab:green",
                                      label="mode (1 fixed, 2 resistive, 3 passive)")
            ax[2].set_ylim(0.5, 3.5)
            ax[2].set_yticks([1, 2, 3])
            ax[2].set_ylabel("mode")
        (self.cur,) = ax[3].plot([], [], color="tab:red", lw=0.8, label="motor current")
        ax[3].set_ylabel("current [A]")
        ax[3].set_xlabel("time [s] (0 = newest sample)")
        ax[0].set_xlim(-window_s, 0.0)
        for a in ax:
            a.grid(True, alpha=0.3)
            a.legend(loc="upper left", fontsize=8)
        self.status = ax[0].text(0.99, 0.95, "", transform=ax[0].transAxes, ha="right",
                                 va="top", fontsize=8)
        self.fig.suptitle(title, fontsize=10)
        self.lines = {0: (self.f_ref, self.f_s), 1: (self.a_des, self.a_meas), 2: (self.mode,),
                      3: (self.cur,)}
        for lines in self.lines.values():
            for ln in lines:
                ln.set_animated(True)
        self.status.set_animated(True)
        self.window_s = window_s
        self.backgrounds = None
        self.full_redraws = 0

    def _ranges_ok(self, data: dict) -> bool:
        """Grows a panel's y-range to hold its data, or shrinks it when they fill < 1/5;
        returns False when any range changed (the background must be redrawn)."""
        ok = True
        for k in data:
            lo, hi = data[k]
            if lo is None:
                continue
            ylo, yhi = self.ax[k].get_ylim()
            span = max(hi - lo, 1e-9)
            if lo < ylo or hi > yhi or span < (yhi - ylo) / 5.0:
                # Headroom of a whole span each side: a growing signal (a sine whose window
                # fills, a mode change) re-ranges once or twice instead of at every new peak;
                # each full redraw costs 150-470 ms on this VM against 20-50 ms for the lines.
                pad = span
                self.ax[k].set_ylim(lo - pad, hi + pad)
                ok = False
        return ok

    def update(self, w: Window, status: str) -> None:
        status_in = status
        np = require("numpy", "python3-numpy", "numpy")

        ranges = {0: (None, None), 1: (None, None), 3: (None, None)}
        if self.rotary:
            ranges[2] = (None, None)
        a = w.rows()
        if a is not None:
            t = (a[:, 0] - a[-1, 0]) * 1e-9
            if self.rotary:  # the torque command, the position error in mrad
                third = (a[:, 3] - a[:, 4]) * 1e3
                first = a[:, 8]
            else:
                third = a[:, 6]
                first = a[:, 1]
            te, cols = envelope(t, [first, a[:, 2], a[:, 3], a[:, 4], a[:, 5], third], BUCKETS)
            for line, c in zip((self.f_ref, self.f_s, self.a_des, self.a_meas, self.cur,
                                self.mode), cols):
                line.set_data(te, c)
            ranges = {0: (min(cols[0].min(), cols[1].min()), max(cols[0].max(), cols[1].max())),
                      1: (min(cols[2].min(), cols[3].min()), max(cols[2].max(), cols[3].max())),
                      3: (cols[4].min(), cols[4].max())}
            if self.rotary:
                ranges[2] = (cols[5].min(), cols[5].max())
            last = a[-1]
            # The run's time: the cycle index times the loop's period (from the samples' own
            # stamps), not the clock's time since boot.
            period = ((a[-1, 0] - a[0, 0]) / (a[-1, 7] - a[0, 7]) * 1e-9
                      if len(a) > 1 and a[-1, 7] > a[0, 7] else 1e-3)
            status = f"cycle {int(last[7])}, t {last[7] * period:.1f} s"
            if not self.rotary:
                status += f", mode {MODE_NAMES.get(int(last[6]), last[6])}"
            status += f", {status_in}"
        self.status.set_text(status)
        canvas = self.fig.canvas
        if not self._ranges_ok(ranges) or self.backgrounds is None:
            canvas.draw()  # axes, ticks, legends (the animated artists are left out)
            if self.full_redraws == 0:
                # Lay out once; re-solving the constrained layout at every full redraw would
                # move the axes under the saved backgrounds.
                self.fig.set_layout_engine("none")
            self.backgrounds = [canvas.copy_from_bbox(ax.bbox) for ax in self.ax]
            self.full_redraws += 1
        for k, ax in enumerate(self.ax):
            canvas.restore_region(self.backgrounds[k])
            for ln in self.lines[k]:
                ax.draw_artist(ln)
            if k == 0:
                ax.draw_artist(self.status)
            canvas.blit(ax.bbox)

    def save(self, path: str) -> None:
        """The current frame, every artist drawn (for --headless)."""
        for lines in self.lines.values():
            for ln in lines:
                ln.set_animated(False)
        self.status.set_animated(False)
        self.fig.savefig(path, dpi=DPI)


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    src = p.add_mutually_exclusive_group()
    src.add_argument("--url", default=None, help="udpm://GROUP:PORT (default LCM's)")
    src.add_argument("--file", help="an LCM log being written")
    p.add_argument("--window", type=float, default=10.0, help="seconds shown (default 10)")
    # 12 by default: frames are paced, and a full redraw (an axis re-range) takes several frame
    # periods; pacing at 12 keeps the average at or above the 10 Hz a live view needs.
    p.add_argument("--rate", type=float, default=12.0, help="redraws per second (default 12)")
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
    matplotlib = require("matplotlib", "python3-matplotlib", "matplotlib")

    if a.headless:
        matplotlib.use("Agg")
    import matplotlib.pyplot as plt  # noqa: PLC0415

    w = Window(a.window)
    title = a.file or a.url or "udpm"
    view = None  # made at the first samples: their rig picks the layout
    period = 1.0 / a.rate
    frames, start, last_data = 0, time.monotonic(), time.monotonic()
    draw_times: list[float] = []
    if not a.headless:
        plt.ion()
        plt.show()
    next_frame = time.monotonic()
    while True:
        got = source.poll()
        if view is None and got:
            view = View(plt, a.window, title, getattr(got[0], "rig", 1))
        w.add_all(got)
        now = time.monotonic()
        if got:
            last_data = now
        t_draw = time.monotonic()
        if view is None:
            if a.headless and a.file and now - last_data > a.idle:
                break
            time.sleep(period)
            continue
        view.update(w, f"{w.received} samples received")
        if not a.headless:
            if not plt.fignum_exists(view.fig.number):
                break
            view.fig.canvas.flush_events()
        draw_times.append(time.monotonic() - t_draw)
        frames += 1
        if a.headless and a.frames and frames >= a.frames:
            break
        if a.headless and a.file and not got and now - last_data > a.idle:
            break
        next_frame += period
        time.sleep(max(0.0, next_frame - time.monotonic()))
        if next_frame < time.monotonic() - period:
            next_frame = time.monotonic()  # fell behind: do not try to catch up
    if view is None:
        view = View(plt, a.window, title)
    if a.headless:
        view.save(a.out)
    elapsed = time.monotonic() - start
    worst = max(draw_times[1:], default=draw_times[0] if draw_times else 0.0)
    print(f"live_view.py: {frames} frames in {elapsed:.2f} s ({frames / elapsed:.1f} Hz), "
          f"{w.received} samples, {0 if w.rows() is None else len(w.rows())} in the last "
          f"{a.window:g} s; slowest redraw "
          f"after the first {worst * 1e3:.0f} ms, {view.full_redraws} full redraws")
    return 0


if __name__ == "__main__":
    sys.exit(main())
