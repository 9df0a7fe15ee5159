"""H-infinity force controller for the SRPAR as the rig has it (README, "The rig design").

The plant of every operation mode is the velocity-source model of the SRPAR (Eq. 20 with the
drive as a velocity source): the motor velocity w_m [rad/s] in, the spring force F_s [N] out,

    F_s / w_m = K_s / (rho N_p s) * (J_l s^2 + C_l s + K_h) / (J_l s^2 + C_l s + K_h + K_s J^2),

J_l = J_plat + J_h, C_l = C_plat + C_h, parameters from config/srpar/platform.yaml and the
patient file; the command reaches the motor D samples after it is written (the CANopen
transport and the drive's velocity loop, D from config/srpar/design_rrdmjls_rig.yaml, the same
D the RR-DMJLS rig design uses).

The synthesis is continuous-time control.mixsyn on one mode (the design mode) with the delay as
a Pade approximation; every evaluation is the exact 1 kHz loop: ZOH of the plant, z^-D, and the
ZOH discretization of the controller that `seactl design hinf --c2d` ships, for all three modes
and for D and D + 1 samples.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field

import numpy as np
import yaml

import control as ct
import hinf_synthesis as hs

REPO = os.path.abspath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
CONFIG = os.path.join(REPO, "config", "srpar")
MODES = ("fixed", "resistive", "passive")


# ------------------------------------------------------------------------------------------------
# Parameters from the shipped configuration
# ------------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class RigPlant:
    k_s: float            # K_s [N/m]
    a: float              # rho N_p [rad/m]
    jac: float            # J [m/rad]
    t_s: float            # T_s [s]
    delay: int            # D [samples]: transport + the drive's equivalent delay
    modes: dict = field(default_factory=dict)   # mode -> (J_l, C_l, K_h)

    @property
    def force_gain(self) -> float:   # K_s / (rho N_p) [N per rad of motor]
        return self.k_s / self.a


def load_rig_plant(config_dir: str = CONFIG) -> RigPlant:
    """platform.yaml, the patient it names in run_default.yaml, and the delay of
    design_rrdmjls_rig.yaml (one source for D, shared with the RR-DMJLS rig design)."""
    def load(name):
        with open(os.path.join(config_dir, name), encoding="utf-8") as f:
            return yaml.safe_load(f)
    design = load("design_rrdmjls_rig.yaml")
    plat = load(design["platform"])
    pat = load(design["patient"])
    tr = plat["transmission"]
    a = 2.0 * math.pi / float(tr["screw_lead"]) * float(tr["pulley_ratio"])
    modes = {}
    for m in MODES:
        h = pat["modes"][m]
        # float(): PyYAML (YAML 1.1) reads exponent forms without a '.' ("1.0e5" has one,
        # "4e5" would not) as strings; yaml-cpp reads both, so both must work here.
        modes[m] = (float(plat["platform"]["inertia"]) + float(h["inertia"]),
                    float(plat["platform"]["damping"]) + float(h["damping"]),
                    float(h["stiffness"]))
    return RigPlant(k_s=float(plat["spring"]["stiffness"]), a=a, jac=float(tr["jacobian"]),
                    t_s=float(plat["sample_time"]),
                    delay=int(design["delay"]["transport"]) + int(design["delay"]["drive"]),
                    modes=modes)


def plant_rig(rp: RigPlant, mode: str) -> hs.Zpk:
    """F_s / w_m of one mode, without the delay."""
    j_l, c_l, k_h = rp.modes[mode]
    num = np.array([j_l, c_l, k_h]) * rp.force_gain
    den = np.polymul([1.0, 0.0], [j_l, c_l, k_h + rp.k_s * rp.jac ** 2])
    return hs.Zpk.from_poly(num, den)


# ------------------------------------------------------------------------------------------------
# The specification as weights (README, "The rig design": every number and its reason)
# ------------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class RigSpec:
    design_mode: str = "fixed"          # stiffest load: least phase at crossover, sets the margins
    f_b: float = 11.0                   # [Hz] w_e crossover: the 10 Hz spec + 10 % (README)
    m_s_db: float = 6.0                 # peak |S| allowed: GM >= 6 dB, PM >= 29 deg
    eps_s: float = 1e-4                 # |S| at DC (w_e's low-frequency level is 1/eps)
    we_order: int = 2                   # 40 dB/dec: integral action beyond the plant's own
    u_lo: float = 4.0                   # [(rad/s)/N] |K S| allowed up to f_r
    u_hi: float = 0.05                  # [(rad/s)/N] |K S| allowed at high frequency
    f_r: float = 50.0                   # [Hz] where the command roll-off starts
    wu_order: int = 2                   # 40 dB/dec roll-off of |K S| above f_r
    pade_order: int = 3
    perturb: float = 1e-6               # plant integrator moved to -perturb * w_b (synthesis only)
    fast_factor: float = 1.0            # residualize controller dynamics above this * pi/T_s
    pz_tol: float = 0.01                # cancel pole/zero pairs closer than this (relative)
    reduce_tol: float = 0.01            # ||Delta T||_inf and peak |S| tolerance of a reduction
    # [N rms] potentiometer: 0.4 N of ADC noise + a ~1 N quantum (design_rrdmjls_rig.yaml's
    # estimator.force_noise); only for the command-noise figures, not a weight
    force_noise: float = 0.49

    @property
    def w_b(self) -> float:
        return 2.0 * math.pi * self.f_b

    @property
    def w_r(self) -> float:
        return 2.0 * math.pi * self.f_r


def weight_we_rig(spec: RigSpec) -> hs.Zpk:
    """w_e = prod_{order} (s / M^(1/n) + w_b) / (s + w_b eps^(1/n)): |w_e| = 1/eps at DC, falls
    with 20 n dB/dec, crosses 1 near w_b and tends to 1/M_s: ||w_e S|| <= 1 asks for
    |S| <= eps at DC, the bandwidth w_b and a peak |S| <= M_s."""
    n = spec.we_order
    m = 10 ** (-spec.m_s_db / 20 / n)
    e = spec.eps_s ** (1.0 / n)
    return hs.Zpk(np.full(n, -spec.w_b / m, complex), np.full(n, -spec.w_b * e, complex), m ** n)


def weight_wu_rig(spec: RigSpec) -> hs.Zpk:
    """w_u = (1/u_lo) prod_{order} (1 + s/w_r) / (1 + s/(w_r r)), r = (u_lo/u_hi)^(1/n):
    |K S| (reference and sensor noise to command) <= u_lo below f_r, falling with 20 n dB/dec
    above it, to u_hi."""
    n = spec.wu_order
    r = (spec.u_lo / spec.u_hi) ** (1.0 / n)
    return hs.Zpk(np.full(n, -spec.w_r, complex), np.full(n, -spec.w_r * r, complex),
                  r ** n / spec.u_lo)


def pade_zpk(tau: float, order: int) -> hs.Zpk:
    num, den = ct.pade(tau, order)
    return hs.Zpk.from_poly(num, den)


def design_delay(rp: RigPlant) -> float:
    """The continuous delay of the sampled loop: D samples plus half a sample of the plant's hold."""
    return (rp.delay + 0.5) * rp.t_s


# ------------------------------------------------------------------------------------------------
# Synthesis
# ------------------------------------------------------------------------------------------------

def _tf(z: hs.Zpk):
    return ct.tf(z.num(), z.den())


def synthesize_rig(rp: RigPlant, spec: RigSpec):
    """control.mixsyn(G_design * Pade, w_e, w_u) on the design mode; (K, gamma, rcond)."""
    g = hs.move_integrators(plant_rig(rp, spec.design_mode), -spec.perturb * spec.w_b)
    gd = ct.ss(_tf(g) * _tf(pade_zpk(design_delay(rp), spec.pade_order)))
    kss, _, (gamma, rcond) = ct.mixsyn(gd, _tf(weight_we_rig(spec)), _tf(weight_wu_rig(spec)))
    return hs._ss_to_zpk(kss, spec.w_b), float(gamma), [float(x) for x in rcond]


# ------------------------------------------------------------------------------------------------
# The 1 kHz loop: ZOH plant, z^-D, ZOH controller
# ------------------------------------------------------------------------------------------------

def with_input_delay(sys_, d: int):
    """(A, B, C, D) of sys_ fed through d unit delays."""
    a, b, c, dd = sys_
    if d == 0:
        return sys_
    n = a.shape[0]
    ad = np.eye(d, k=-1)
    bd = np.zeros((d, 1)); bd[0, 0] = 1.0
    cd = np.zeros((1, d)); cd[0, -1] = 1.0
    a2 = np.block([[a, b @ cd], [np.zeros((d, n)), ad]])
    return a2, np.vstack([np.zeros((n, 1)), bd]), np.hstack([c, dd @ cd]), np.zeros((1, 1))


def sampled_plant(rp: RigPlant, mode: str, d: int):
    return with_input_delay(hs.c2d_zoh(plant_rig(rp, mode).ss(), rp.t_s), d)


def analyze_rig_loop(rp: RigPlant, k: hs.Zpk, mode: str, d: int, spec: RigSpec) -> dict:
    """Unit negative feedback u = K_d (F_d - F_s) at 1/T_s with the plant of `mode` and d samples
    of delay: stability, margins, peak |S|, |T|, the -3 dB force bandwidth (the first frequency
    where |T| = |F_s/F_d| falls below 1/sqrt(2)), |S| at the run's 0.25 Hz, the controller's gain
    at f_r and at Nyquist, and the command noise of white sensor noise (rms of u and of its
    sample-to-sample change, per N rms of noise)."""
    t = rp.t_s
    gd, kd = sampled_plant(rp, mode, d), hs.c2d_zoh(k.ss(), t)
    poles = hs.closed_loop_poles(gd, kd)

    def lf(w):
        zz = np.exp(1j * np.atleast_1d(w) * t)
        return hs.ss_response(gd, zz) * hs.ss_response(kd, zz)

    w = np.logspace(-3, math.log10(math.pi / t), 12001)
    mg = hs._margins(lf, w)
    lv = lf(w)
    sens, comp = 1.0 / (1.0 + lv), lv / (1.0 + lv)
    below = np.nonzero(np.abs(comp) < 1.0 / math.sqrt(2.0))[0]
    bw = float(w[below[0]] / (2 * math.pi)) if below.size else math.inf
    # white noise: sigma_u^2 = sigma_n^2 (1/pi) int_0^pi |K S(e^{j theta})|^2 d theta
    th = np.linspace(1e-6, math.pi, 20001)   # z = 1 is the plant integrator, where K S = 0
    ks = hs.ss_response(kd, np.exp(1j * th)) / (1.0 + lf(th / t))
    dks = ks * (1.0 - np.exp(-1j * th))
    kv = lambda f: float(abs(hs.ss_response(kd, np.exp(2j * math.pi * f * t))[0]))  # noqa: E731
    wc = mg["wc"]
    return {
        "mode": mode, "delay_samples": d, "max_abs_pole": float(np.max(np.abs(poles))),
        "stable": bool(np.max(np.abs(poles)) < 1.0),
        "wc": wc, "pm_deg": mg["pm_deg"], "gm_db": mg["gm_db"],
        # how many more samples of delay the loop takes before the phase margin is gone
        "delay_margin_samples": (math.radians(mg["pm_deg"]) / (wc * t)) if wc else math.inf,
        "peak_S_db": float(20 * math.log10(np.max(np.abs(sens)))),
        "peak_T": float(np.max(np.abs(comp))),
        "bandwidth_hz": bw,
        "S_at_0_25_hz": float(abs(sens[np.argmin(abs(w - 2 * math.pi * 0.25))])),
        "K_at_f_r": kv(spec.f_r), "K_at_nyquist": kv(0.5 / t),
        "command_noise_per_n": float(math.sqrt(np.trapezoid(np.abs(ks) ** 2, th) / math.pi)),
        "command_change_noise_per_n":
            float(math.sqrt(np.trapezoid(np.abs(dks) ** 2, th) / math.pi)),
    }


def all_loops(rp: RigPlant, k: hs.Zpk, spec: RigSpec):
    return [analyze_rig_loop(rp, k, m, d, spec) for m in MODES for d in (rp.delay, rp.delay + 1)]


# ------------------------------------------------------------------------------------------------
# Reduction (same rule as hs.reduce_controller, judged on the rig's own loops)
# ------------------------------------------------------------------------------------------------

def _sampled_peak_s(rp: RigPlant, k: hs.Zpk):
    """(max |pole|, peak |S|) over the three modes, D samples, exact 1 kHz loop."""
    t, zmax, smax = rp.t_s, 0.0, 0.0
    zs = np.exp(1j * np.logspace(-3, math.log10(math.pi / t), 4001) * t)
    kd = hs.c2d_zoh(k.ss(), t)
    for m in MODES:
        gd = sampled_plant(rp, m, rp.delay)
        zmax = max(zmax, float(np.max(np.abs(hs.closed_loop_poles(gd, kd)))))
        smax = max(smax, float(np.max(np.abs(
            1.0 / (1.0 + hs.ss_response(gd, zs) * hs.ss_response(kd, zs))))))
    return zmax, smax


def reduce_rig_controller(rp: RigPlant, k: hs.Zpk, spec: RigSpec):
    """Residualize zeros, then poles, faster than fast_factor * pi/T_s (the fastest first, DC
    gain kept, K kept proper), then cancel real pole/zero pairs closer than pz_tol. A step is
    kept only if (i) the continuous design loop (design mode, Pade delay) changes by
    ||Delta T||_inf <= reduce_tol and (ii) the exact 1 kHz loops of all three modes stay stable
    with a peak |S| no more than reduce_tol worse than the full controller's."""
    g_design = plant_rig(rp, spec.design_mode)
    pd = pade_zpk(design_delay(rp), spec.pade_order)
    g_loop = hs.Zpk(np.concatenate([g_design.z, pd.z]), np.concatenate([g_design.p, pd.p]),
                    g_design.k * pd.k)
    w_fast = spec.fast_factor * math.pi / rp.t_s
    z, p, gain = list(k.z), list(k.p), k.k
    steps, refused = [], []
    _, s_full = _sampled_peak_s(rp, k)

    def attempt(nz, np_, ng, what):
        nonlocal z, p, gain
        if len(nz) > len(np_):
            refused.append(what + " (would make K improper)")
            return
        cand = hs.Zpk(np.array(nz, complex), np.array(np_, complex), ng)
        meas = hs.reduction_measure(g_loop, k, cand)
        zmax, s_red = _sampled_peak_s(rp, cand)
        info = f"||Delta T||_inf = {meas:.2e}, 1 kHz: max|z| {zmax:.9f}, peak|S| {s_full:.4f} -> {s_red:.4f}"
        if meas <= spec.reduce_tol and zmax < 1.0 and s_red <= (1.0 + spec.reduce_tol) * s_full:
            z, p, gain = nz, np_, ng
            steps.append(f"{what}: {info}")
        else:
            refused.append(f"{what} ({info})")

    for zz in sorted([x for x in z if abs(x) > w_fast and x.imag >= 0], key=lambda x: -abs(x)):
        pair = [zz, np.conj(zz)] if zz.imag > 0 else [zz]
        ng = gain * float(np.real(np.prod([-x for x in pair])))
        attempt([x for x in z if not any(x == y for y in pair)], p, ng,
                f"residualize zero {hs._fmt_root(zz)}")
    for pp in sorted([x for x in p if abs(x) > w_fast and x.imag >= 0], key=lambda x: -abs(x)):
        pair = [pp, np.conj(pp)] if pp.imag > 0 else [pp]
        ng = gain / float(np.real(np.prod([-x for x in pair])))
        attempt(z, [x for x in p if not any(x == y for y in pair)], ng,
                f"residualize pole {hs._fmt_root(pp)}")
    tried = set()
    while True:
        cands = [(abs(zz - pp) / abs(pp), zz, pp) for zz in z for pp in p
                 if zz.imag == 0 and pp.imag == 0 and pp != 0
                 and abs(zz - pp) <= spec.pz_tol * abs(pp) and (zz, pp) not in tried]
        if not cands:
            break
        _, zz, pp = min(cands, key=lambda c: c[0])
        tried.add((zz, pp))
        attempt([x for x in z if x != zz], [x for x in p if x != pp], gain * (zz / pp).real,
                f"cancel zero/pole {hs._fmt_root(zz)}/{hs._fmt_root(pp)}")
    return hs.Zpk(np.array(z, complex), np.array(p, complex), float(np.real(gain))), steps, refused


# ------------------------------------------------------------------------------------------------
# Driver
# ------------------------------------------------------------------------------------------------

def run_rig(spec: RigSpec | None = None, config_dir: str = CONFIG) -> dict:
    spec = spec or RigSpec()
    rp = load_rig_plant(config_dir)
    kfull, gamma, rcond = synthesize_rig(rp, spec)
    kred, steps, refused = reduce_rig_controller(rp, kfull, spec)
    rep = {"plant": {"force_gain": rp.force_gain, "delay_samples": rp.delay,
                     "design_delay_s": design_delay(rp), "t_s": rp.t_s,
                     "modes": {m: {"J_l": v[0], "C_l": v[1], "K_h": v[2],
                                   **hs._zpk_json(plant_rig(rp, m))} for m, v in rp.modes.items()}},
           "spec": {k: getattr(spec, k) for k in spec.__dataclass_fields__},
           "gamma": gamma, "rcond": rcond,
           "full": hs._zpk_json(kfull), "reduced": hs._zpk_json(kred),
           "reduction_steps": steps, "reduction_refused": refused, "loops": {}}
    comparisons = {"hinf_rig": kred, "hinf_rig_full": kfull,
                   "hinf_paper": hs.Zpk.from_poly(hs.EQ53_NUM, hs.EQ53_DEN)}
    syn = os.path.join(config_dir, "hinf_synthesized.yaml")
    if os.path.exists(syn):
        with open(syn, encoding="utf-8") as f:
            c = yaml.safe_load(f)["continuous"]
        comparisons["hinf_synthesized"] = hs.Zpk.from_poly(c["num"], c["den"])
    for name, kk in comparisons.items():
        rep["loops"][name] = all_loops(rp, kk, spec)
    rep["_zpk"] = {"reduced": kred, "full": kfull}
    return rep


def rig_polynomials(rep: dict):
    k = rep["_zpk"]["reduced"]
    den = k.den()
    return [float(x) for x in k.num() / den[0]], [float(x) for x in den / den[0]]


def rig_config_text(rep: dict, output_limit: float) -> str:
    num, den = rig_polynomials(rep)
    s = rep["spec"]
    return hs.yaml_text(
        "hinf_rig", "srpar_rig", num, den,
        [f"tools/hinf/hinf_synthesis.py --rig: control.mixsyn on the velocity-source plant ({s['design_mode']} "
         f"mode) with {rep['plant']['delay_samples']} samples of delay, gamma = {rep['gamma']:.4f};",
         f"weights: f_b = {s['f_b']} Hz, M_s = {s['m_s_db']} dB, command roll-off above {s['f_r']} Hz; "
         f"reduced from order {rep['full']['order']} to {rep['reduced']['order']} (README, The rig design)."],
        output_limit)


def rig_text_report(rep: dict) -> str:
    o = ["H-infinity force control of the SRPAR on the rig's plant (velocity source, delay)"]
    pl = rep["plant"]
    o.append(f"  K_s/(rho N_p) = {pl['force_gain']:.6g} N/rad, D = {pl['delay_samples']} samples, "
             f"design delay (D + 1/2) T_s = {pl['design_delay_s'] * 1e3:.2f} ms (Pade order "
             f"{rep['spec']['pade_order']})")
    for m, d in pl["modes"].items():
        o.append(f"  {m:9s}: J_l {d['J_l']:.6g}, C_l {d['C_l']:.6g}, K_h {d['K_h']:.6g}; zeros "
                 f"{hs._roots_str(d['zeros'])}, poles {hs._roots_str(d['poles'])}")
    o.append(f"  spec: {rep['spec']}")
    o.append(f"  mixsyn gamma = {rep['gamma']:.5f}, rcond {['%.1e' % x for x in rep['rcond']]}")
    f, r = rep["full"], rep["reduced"]
    o.append(f"  full (order {f['order']}): zeros {hs._roots_str(f['zeros'])}\n      poles {hs._roots_str(f['poles'])}")
    for s in rep["reduction_steps"]:
        o.append(f"  reduction: {s}")
    for s in rep["reduction_refused"]:
        o.append(f"  not done:  {s}")
    o.append(f"  reduced (order {r['order']}): zeros {hs._roots_str(r['zeros'])}\n      poles "
             f"{hs._roots_str(r['poles'])}, k = {r['gain_k']:.6g}")
    o.append("\n1 kHz loops (ZOH plant, z^-D, ZOH controller); bw = first -3 dB of |F_s/F_d|; "
             "u_n, du_n = command noise rms per N rms of sensor noise:")
    o.append(f"  {'controller':17s} {'mode':9s} {'D':>2s} {'max|z|':>12s} {'w_c':>7s} {'PM':>6s} "
             f"{'GM':>6s} {'DM':>5s} {'|S|pk':>6s} {'|T|pk':>6s} {'bw Hz':>7s} {'|S|.25':>7s} "
             f"{'|K|fr':>6s} {'|K|nyq':>7s} {'u_n':>6s} {'du_n':>6s}")
    for name, loops in rep["loops"].items():
        for l in loops:
            wc = f"{l['wc']:.1f}" if l["wc"] else "-"
            o.append(f"  {name:17s} {l['mode']:9s} {l['delay_samples']:2d} {l['max_abs_pole']:12.9f} "
                     f"{wc:>7s} {l['pm_deg']:6.1f} {l['gm_db']:6.2f} {l['delay_margin_samples']:5.2f} "
                     f"{l['peak_S_db']:6.2f} {l['peak_T']:6.3f} {l['bandwidth_hz']:7.2f} "
                     f"{l['S_at_0_25_hz']:7.4f} {l['K_at_f_r']:6.3f} {l['K_at_nyquist']:7.4f} "
                     f"{l['command_noise_per_n']:6.3f} {l['command_change_noise_per_n']:6.3f}")
    o.append("  (w_c [rad/s], PM [deg], GM [dB], DM = PM / (w_c T_s): further samples of delay "
             "before PM is gone, |S|pk [dB], |K| in (rad/s)/N)")
    return "\n".join(o)
