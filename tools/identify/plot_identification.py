#!/usr/bin/env python3
"""Plot an identification (`seactl identify --out ID.yaml`): the drive's measured velocity
response w_m/u at each line of the multisine, with its 95 % band, against the fitted model,
magnitude and phase (the phase with the identified equivalent delay's line beside it).

usage: plot_identification.py ID.yaml --out ID.png
"""
import argparse
import math
import sys

import yaml


def unwrap(ph):
    """Phases [rad] made continuous: a step of more than pi is a wrap (plot_verification too)."""
    out, off = [], 0.0
    for i, p in enumerate(ph):
        if i and p + off - out[-1] > math.pi:
            off -= 2 * math.pi
        elif i and p + off - out[-1] < -math.pi:
            off += 2 * math.pi
        out.append(p + off)
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("identification")
    ap.add_argument("--out", required=True)
    a = ap.parse_args(argv)
    with open(a.identification) as f:
        doc = yaml.safe_load(f)
    if not isinstance(doc, dict) or doc.get("kind") != "seactl_identification":
        sys.exit(f"{a.identification}: not an identification written by `seactl identify`")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = doc["velocity_response"]
    f = [r[0] for r in rows]
    g = [complex(r[1], r[2]) for r in rows]
    se = [r[3] for r in rows]
    m = [complex(r[4], r[5]) for r in rows]
    d = doc["drive"]
    tau_eq = d["equivalent_delay"]["value"]

    fig, (ax1, ax2) = plt.subplots(2, 1, sharex=True, figsize=(8, 7))
    mag = [abs(x) for x in g]
    lo = [max(abs(x) - 1.96 * s, 1e-6) for x, s in zip(g, se)]
    hi = [abs(x) + 1.96 * s for x, s in zip(g, se)]
    ax1.fill_between(f, [20 * math.log10(v) for v in lo], [20 * math.log10(v) for v in hi],
                     color="C0", alpha=0.25, label="measured, 95 %")
    ax1.semilogx(f, [20 * math.log10(v) for v in mag], "o", ms=3, color="C0", label="measured")
    ax1.semilogx(f, [20 * math.log10(abs(x)) for x in m], "-", color="C1",
                 label=f"model: K {d['gain']['value']:.3f}, f_n {d['natural_frequency']['value']:.0f} Hz, "
                       f"zeta {d['damping']['value']:.2f}")
    ax1.axhline(20 * math.log10(d["gain"]["value"] / math.sqrt(2)), color="0.6", ls=":",
                label=f"-3 dB: {d['bandwidth']['value']:.1f} +- {d['bandwidth']['ci95']:.1f} Hz")
    ax1.set_ylabel("|w_m / u| [dB]")
    ax1.grid(True, which="both", alpha=0.3)
    ax1.legend(fontsize=8)
    ax1.set_title(f"seactl identify: {doc['run_file']} ({doc['backend']}), "
                  f"K_s {doc['motor_load']['spring_stiffness']['value']:.0f} N/m")
    ax2.semilogx(f, [math.degrees(p) for p in unwrap([math.atan2(x.imag, x.real) for x in g])], "o",
                 ms=3, color="C0", label="measured")
    ax2.semilogx(f, [math.degrees(p) for p in unwrap([math.atan2(x.imag, x.real) for x in m])], "-",
                 color="C1", label="model")
    ax2.semilogx(f, [-360.0 * fi * tau_eq for fi in f], "--", color="0.5",
                 label=f"equivalent delay {1e3 * tau_eq:.2f} ms")
    ax2.set_xlabel("frequency [Hz]")
    ax2.set_ylabel("phase [deg]")
    ax2.grid(True, which="both", alpha=0.3)
    ax2.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(a.out, dpi=110)
    print(f"wrote {a.out}")


if __name__ == "__main__":
    main()
