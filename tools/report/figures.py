"""One PNG per paper figure, from the runs' JSON and LCM logs (make_report.py calls these).

Each function takes (results, log_of, outdir) and returns the PNG's file name in outdir. Axes
carry units, every line a legend entry; the size (12 x ~7 in at 100 dpi) reads at a README's
width."""

from __future__ import annotations

import functools
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from decode_log import load_types, samples  # noqa: E402

DPI = 100
MODES = ("fixed", "resistive", "passive")
PAYLOADS = ("no_payload", "disk_0.5kg", "disk_1kg", "disk_2kg", "disk_5kg")  # Table 11
MODE_COLOURS = {"fixed": "tab:gray", "resistive": "tab:blue", "passive": "tab:red"}
JACOBIAN = 0.03  # J [m/rad] of config/srpar/platform.yaml, read below when available


@functools.lru_cache(maxsize=None)
def _types():
    return load_types(None)


@functools.lru_cache(maxsize=None)
def jacobian() -> float:
    import yaml  # noqa: PLC0415

    here = os.path.dirname(os.path.abspath(__file__))
    path = os.path.join(here, "..", "..", "config", "srpar", "platform.yaml")
    with open(path) as f:
        doc = yaml.safe_load(f)

    def find(node):
        if isinstance(node, dict):
            for k, v in node.items():
                if k == "jacobian":
                    return float(v)
                got = find(v)
                if got is not None:
                    return got
        return None

    return find(doc) or JACOBIAN


def trace(results, log_of, run_id: str, name: str) -> dict:
    """The log of run `run_id` (experiment log `name`) as numpy columns, t from 0 [s]."""
    r = results.get(run_id, {})
    path = log_of(r, name)
    if path is None:
        raise FileNotFoundError(f"no log for {run_id} ({r.get('error', 'no such run')})")
    rows = samples(path, _types())
    if not rows:
        raise ValueError(f"{path}: no samples")
    t0 = rows[0].time_ns
    out = {"t": np.array([(s.time_ns - t0) * 1e-9 for s in rows])}
    for f in ("force_reference", "spring_force", "ankle_angle", "ankle_velocity", "desired_angle",
              "command", "motor_current", "mode", "supervisor_state"):
        out[f] = np.array([getattr(s, f) for s in rows], dtype=float)
    running = out["supervisor_state"] == 1  # the controller's cycles, not the safe stop
    return {k: v[running] for k, v in out.items()}


def save(fig, outdir: str, name: str) -> str:
    fig.savefig(os.path.join(outdir, name), dpi=DPI, metadata={"Software": None})
    plt.close(fig)
    return name


def label(r: dict) -> str:
    c = r.get("controller", "?")
    return {"rrdmjls": "RR-DMJLS", "hinf": "H-infinity"}.get(c, c)


def mode_axis(ax):
    ax.set_ylim(0.5, 3.5)
    ax.set_yticks([1, 2, 3])
    ax.set_yticklabels(["1 fixed", "2 resist.", "3 passive"])
    ax.set_ylabel("Markov mode")


def _steps(results, log_of, outdir, preset: str, modes, fig_name: str, title: str) -> str:
    fig, ax = plt.subplots(2, len(modes), figsize=(12, 6), sharex=True,
                           gridspec_kw={"height_ratios": [3, 1]}, constrained_layout=True)
    for k, (m, caption) in enumerate(modes):
        rid = f"steps_{preset}_{m}"
        name = "force_steps_switch" if m == "resistive-passive" else "force_steps"
        tr = trace(results, log_of, rid, name)
        r = results[rid]
        ax[0, k].plot(tr["t"], tr["force_reference"], color="k", lw=1.2, label="F_d desired")
        ax[0, k].plot(tr["t"], tr["spring_force"], color="tab:blue", lw=0.8, label="F_s measured")
        ax[0, k].set_title(f"({'ABC'[k]}) {caption}: e_qc {r.get('e_qc_percent', float('nan')):.2f} %",
                           fontsize=10)
        ax[0, k].set_ylabel("spring force [N]")
        ax[0, k].grid(True, alpha=0.3)
        ax[0, k].legend(loc="upper right", fontsize=8)
        ax[1, k].step(tr["t"], tr["mode"], where="post", color="tab:green",
                      label="controller's mode")
        if m == "resistive-passive":
            for a in ax[:, k]:
                a.axvline(4.0, color="tab:red", ls="--", lw=1, label="user turns passive")
        mode_axis(ax[1, k])
        ax[1, k].set_xlabel("time [s]")
        ax[1, k].grid(True, alpha=0.3)
        ax[1, k].legend(loc="upper right", fontsize=8)
    fig.suptitle(title)
    return save(fig, outdir, fig_name)


def p1_fig6(results, log_of, outdir):
    return _steps(results, log_of, outdir, "paper_rrdmjls",
                  [("fixed", "fixed mode"), ("resistive", "resistive mode"),
                   ("resistive-passive", "resistive, passive from 4 s")],
                  "p1_fig06_rrdmjls_force_steps.png",
                  "Paper 1, Fig. 6: RR-DMJLS force steps (reproduction preset)")


def p1_fig8(results, log_of, outdir):
    return _steps(results, log_of, outdir, "paper_hinf",
                  [("fixed", "fixed mode"), ("resistive", "resistive mode"),
                   ("passive", "passive mode")],
                  "p1_fig08_hinf_force_steps.png",
                  "Paper 1, Fig. 8: H-infinity (synthesized) force steps (reproduction preset)")


def product_steps(results, log_of, outdir):
    r = results.get("steps_product_fixed", {})
    return _steps(results, log_of, outdir, "product",
                  [("fixed", "fixed mode"), ("resistive", "resistive mode"),
                   ("passive", "passive mode")],
                  "product_force_steps.png",
                  f"The product's design (run_default.yaml, {label(r)}): force steps")


def p1_fig7(results, log_of, outdir):
    fig, ax = plt.subplots(2, 1, figsize=(12, 6), sharex=True,
                           gridspec_kw={"height_ratios": [3, 1]}, constrained_layout=True)
    for rid, colour in (("markov_paper_rrdmjls", "tab:blue"), ("markov_product", "tab:orange")):
        tr = trace(results, log_of, rid, "markov_switch")
        who = "reproduction" if "paper" in rid else "product"
        if rid == "markov_paper_rrdmjls":
            ax[0].plot(tr["t"], tr["force_reference"], color="k", lw=1.2, label="F_d desired")
        ax[0].plot(tr["t"], tr["spring_force"], color=colour, lw=0.8,
                   label=f"F_s measured, {label(results[rid])} ({who})")
        ax[1].step(tr["t"], tr["mode"], where="post", color=colour,
                   label=f"controller's mode ({who})")
    for a in ax:
        a.axvline(15.0, color="tab:red", ls="--", lw=1, label="user: resistive -> passive")
        a.grid(True, alpha=0.3)
        a.legend(loc="upper right", fontsize=8)
    ax[0].set_ylabel("spring force [N]")
    mode_axis(ax[1])
    ax[1].set_xlabel("time [s]")
    fig.suptitle("Paper 1, Fig. 7: 50 N 0.2 Hz force sine, the user resistive then passive")
    return save(fig, outdir, "p1_fig07_markov_switch.png")


def _bode(ax_mag, ax_ph, run: dict, modes=MODES):
    for m in run.get("modes", []):
        if m["mode"] not in modes:
            continue
        c = MODE_COLOURS[m["mode"]]
        bw = m.get("bandwidth_hz")
        if m.get("small_signal") is False:
            # Issue 21: measured while a limit bound: the limit's response, drawn dashed.
            lab = f"{m['mode']} (a limit bound: no figure)"
            ax_mag.semilogx(m["frequency_hz"], m["magnitude_db"], color=c, ls="--", label=lab)
            ax_ph.semilogx(m["frequency_hz"], m["phase_deg"], color=c, ls="--", label=m["mode"])
            continue
        lab = f"{m['mode']} (BW {bw:.2f} Hz)" if bw else f"{m['mode']} (BW > sweep)"
        ax_mag.semilogx(m["frequency_hz"], m["magnitude_db"], color=c, label=lab)
        ax_ph.semilogx(m["frequency_hz"], m["phase_deg"], color=c, label=m["mode"])
        if bw:
            ax_mag.plot([bw], [-3.0], "o", color=c, ms=4)
            ax_ph.plot([bw], [m["phase_at_cutoff_deg"]], "o", color=c, ms=4)
    ax_mag.axhline(-3.0, color="k", ls=":", lw=1, label="-3 dB")
    ax_mag.set_ylabel("|F_s / F_d| [dB]")
    ax_ph.set_ylabel("phase [deg]")
    ax_ph.set_xlabel("frequency [Hz]")
    for a in (ax_mag, ax_ph):
        a.grid(True, which="both", alpha=0.3)
    ax_mag.legend(loc="lower left", fontsize=8)


def p1_fig9(results, log_of, outdir):
    fig, ax = plt.subplots(2, 3, figsize=(14, 7), sharex=True, constrained_layout=True)
    cols = [("chirp_paper_hinf", "(A) reproduction: H-infinity, synthesized"),
            ("chirp_paper_rrdmjls", "(B) reproduction: RR-DMJLS, Table 2"),
            ("chirp_product", "the product's design, rig drive, 30 N")]
    for k, (rid, title) in enumerate(cols):
        r = results.get(rid, {})
        _bode(ax[0, k], ax[1, k], r)
        ax[0, k].set_title(title + (f" ({label(r)})" if "product" in rid else ""), fontsize=10)
        ax[0, k].set_ylim(-30, 6)
    fig.suptitle("Paper 1, Fig. 9: closed-loop force response to a 100 N 0-8 Hz chirp "
                 "(the product: 30 N, no limit binds)")
    return save(fig, outdir, "p1_fig09_force_chirp.png")


def _impedance(results, log_of, ax_col, rid: str, title: str):
    tr = trace(results, log_of, rid, "impedance")
    j = jacobian()
    r = results[rid]
    ax_col[0].plot(tr["t"], j * tr["force_reference"], color="tab:blue", lw=1.0,
                   label="J F_d desired")
    ax_col[0].plot(tr["t"], j * tr["spring_force"], color="tab:red", lw=0.7,
                   label="J F_s measured")
    ax_col[0].set_ylabel("platform torque [N m]")
    kr = [r.get(p, {}).get("kr", float("nan")) for p in ("resistive", "passive")]
    ax_col[0].set_title(f"{title}: K_r {kr[0]:.2f} / {kr[1]:.2f} N m/rad (res. / pass.)",
                        fontsize=10)
    ax_col[1].plot(tr["t"], tr["desired_angle"], color="tab:blue", lw=1.0, label="phi_l desired")
    ax_col[1].plot(tr["t"], tr["ankle_angle"], color="tab:red", lw=0.8, label="phi_l measured")
    ax_col[1].set_ylabel("ankle angle [rad]")
    ax_col[2].plot(tr["t"], tr["ankle_velocity"], color="tab:red", lw=0.8,
                   label="w_l measured")
    ax_col[2].set_ylabel("ankle velocity [rad/s]")
    ax_col[3].step(tr["t"], tr["mode"], where="post", color="tab:green",
                   label="controller's mode")
    mode_axis(ax_col[3])
    ax_col[3].set_xlabel("time [s]")
    for a in ax_col:
        a.axvline(10.0, color="k", ls="--", lw=0.8)
        a.grid(True, alpha=0.3)
        a.legend(loc="upper right", fontsize=7)


def p1_fig10(results, log_of, outdir):
    fig, ax = plt.subplots(4, 2, figsize=(13, 9), sharex=True, constrained_layout=True)
    _impedance(results, log_of, ax[:, 0], "impedance_paper_rrdmjls_bv0", "(A) K_v 15, B_v 0")
    _impedance(results, log_of, ax[:, 1], "impedance_paper_rrdmjls_bv5", "(B) K_v 15, B_v 5")
    fig.suptitle("Paper 1, Fig. 10: impedance control over RR-DMJLS, resistive 0-10 s, "
                 "passive 10-20 s (dashed)")
    return save(fig, outdir, "p1_fig10_impedance_rrdmjls.png")


def p1_fig11(results, log_of, outdir):
    fig, ax = plt.subplots(4, 2, figsize=(13, 9), sharex=True, constrained_layout=True)
    _impedance(results, log_of, ax[:, 0], "impedance_paper_hinf_bv0", "H-infinity, K_v 15, B_v 0")
    _impedance(results, log_of, ax[:, 1], "impedance_product_bv0",
               f"the product ({label(results.get('impedance_product_bv0', {}))}), K_v 15, B_v 0")
    fig.suptitle("Paper 1, Fig. 11: impedance control over H-infinity (left), and the product's "
                 "design (right)")
    return save(fig, outdir, "p1_fig11_impedance_hinf.png")


def p1_fig12(results, log_of, outdir):
    fig, ax = plt.subplots(2, 3, figsize=(14, 7), sharex=True, constrained_layout=True)
    cols = [("impchirp_paper_rrdmjls", "(A) reproduction: RR-DMJLS"),
            ("impchirp_paper_hinf", "(B) reproduction: H-infinity"),
            ("impchirp_product", "the product's design, rig drive, 0.05 rad")]
    for k, (rid, title) in enumerate(cols):
        r = results.get(rid, {})
        for m in r.get("modes", []):
            c = MODE_COLOURS[m["mode"]]
            f = np.array(m["impedance"]["frequency_hz"])
            z = 10 ** (np.array(m["impedance"]["magnitude_db"]) / 20.0)
            ax[0, k].semilogx(f, z, color=c, label=f"{m['mode']}")
            h = 10 ** (np.array(m["force"]["magnitude_db"]) / 20.0)
            ph = np.radians(np.array(m["force"]["phase_deg"]))
            err = 100.0 * np.abs(h * np.exp(1j * ph) - 1.0)
            ax[1, k].semilogx(f, err, color=c, label=m["mode"])
        kv = (r.get("modes") or [{}])[0].get("kv", 15.0)
        ax[0, k].axhline(kv, color="k", ls=":", lw=1, label=f"K_v = {kv:g}")
        ax[0, k].set_title(title + (f" ({label(r)})" if "product" in rid else ""), fontsize=10)
        ax[0, k].set_ylabel("|J F_s / phi_e| [N m/rad]")
        ax[0, k].set_ylim(0, 3 * kv)
        ax[1, k].set_ylabel("|F_s / F_d - 1| [%]")
        ax[1, k].set_xlabel("frequency [Hz]")
        ax[1, k].set_ylim(0, 200)
        for a in ax[:, k]:
            a.grid(True, which="both", alpha=0.3)
            a.legend(loc="upper left", fontsize=8)
    fig.suptitle("Paper 1, Fig. 12: rendered impedance and force error, 0.2 rad 0-8 Hz ankle "
                 "chirp, K_v 15, B_v 0 (the product: 0.05 rad, no limit binds)")
    return save(fig, outdir, "p1_fig12_impedance_chirp.png")


def _nyquist(results, key: str, title: str, name: str, outdir: str, zoom: float):
    r = results["nyquist"]
    fig, ax = plt.subplots(1, 2, figsize=(13, 6), constrained_layout=True)
    for a, (xl, yl) in ((ax[0], ((-zoom, 0.5 * zoom), (-zoom, 0.5 * zoom))),
                        (ax[1], ((-2.0, 0.5), (-1.5, 1.0)))):
        first = True
        for c in r[key]:
            if c["tested_joint"]:
                continue
            a.plot(c["re"], c["im"], color="tab:blue", lw=0.6, alpha=0.5,
                   label="box joints (J_l, f_m, h on a 3x3x3 grid)" if first else None)
            first = False
        for c in r[key]:
            if c["tested_joint"]:
                a.plot(c["re"], c["im"], color="tab:red", lw=1.6,
                       label=f"the run file's joint ({r.get('tested_payload', '')}), "
                             f"Ms {c['ms']:.2f}")
        th = np.linspace(0, 2 * np.pi, 400)
        rad = 1.0 / r["ms_circle"]
        a.plot(-1 + rad * np.cos(th), rad * np.sin(th), "k--", lw=1.2,
               label=f"Ms = {r['ms_circle']:g} circle")
        a.plot([-1], [0], "k+", ms=10)
        a.set_xlim(*xl)
        a.set_ylim(*yl)
        a.set_aspect("equal")
        a.set_xlabel("Re L(j w) [-]")
        a.set_ylabel("Im L(j w) [-]")
        a.grid(True, alpha=0.3)
        a.legend(loc="lower left", fontsize=8)
    ax[0].set_title(f"overview; max Ms over the grid {r['max_' + key + '_ms']:.2f}", fontsize=10)
    ax[1].set_title("near -1 (curves entering the circle have Ms > 1.4)", fontsize=10)
    fig.suptitle(title)
    return save(fig, outdir, name)


def p2_fig6(results, log_of, outdir):
    return _nyquist(results, "inner", "Paper 2, Fig. 6: motor-velocity loop L_v, w_dv-hat = 10 "
                    "(reduced units)", "p2_fig06_nyquist_inner.png", outdir, 4.0)


def p2_fig7(results, log_of, outdir):
    return _nyquist(results, "outer", "Paper 2, Fig. 7: link-position loop L_p, w_dv-hat = 10, "
                    "w_dp-hat = 1 (reduced units)", "p2_fig07_nyquist_outer.png", outdir, 4.0)


def p2_fig9(results, log_of, outdir):
    fig, ax = plt.subplots(3, 1, figsize=(12, 8), sharex=True, constrained_layout=True)
    colours = ["tab:blue", "tab:pink", "tab:olive", "tab:purple", "tab:green"]

    for p, c in zip(PAYLOADS, colours):
        rid = f"trapezoid_log_{p}"
        tr = trace(results, log_of, rid, "trapezoid")
        run = results[rid]["runs"][0]
        if p == PAYLOADS[0]:
            ax[0].plot(tr["t"], tr["desired_angle"], color="k", lw=1.0, ls="--", label="q_d")
        ax[0].plot(tr["t"], tr["ankle_angle"], color=c, lw=0.9,
                   label=f"{p} (J_l {run['link_inertia_kg_m2']:.3f} kg m^2)")
        ax[1].plot(tr["t"], 1e3 * (tr["desired_angle"] - tr["ankle_angle"]), color=c, lw=0.8,
                   label=f"{p}: |e|_p {1e3 * run['mean_abs_position_error_rad']:.2f} mrad")
        ax[2].plot(tr["t"], tr["command"], color=c, lw=0.6, label=p)
    ax[0].set_ylabel("link position q [rad]")
    ax[1].set_ylabel("error q_d - q [mrad]")
    ax[2].set_ylabel("motor torque [N m]")
    ax[2].set_xlabel("time [s]")
    for a in ax:
        a.grid(True, alpha=0.3)
        a.legend(loc="upper right", fontsize=8)
    fig.suptitle("Paper 2, Fig. 9: the trapezoid with each payload, gains scheduled")
    return save(fig, outdir, "p2_fig09_trapezoid.png")


FIGURES = [
    ("p1_fig06", p1_fig6), ("p1_fig07", p1_fig7), ("p1_fig08", p1_fig8), ("p1_fig09", p1_fig9),
    ("p1_fig10", p1_fig10), ("p1_fig11", p1_fig11), ("p1_fig12", p1_fig12),
    ("p2_fig06", p2_fig6), ("p2_fig07", p2_fig7), ("p2_fig09", p2_fig9),
    ("product_steps", product_steps),
]
