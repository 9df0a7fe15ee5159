#!/usr/bin/env python3
"""H-infinity mixed-sensitivity force controller for the SRPAR (Jutinico et al. 2017, Sec. 3.2).

Builds two design plants (input: commanded motor velocity w_d [rad/s], output: spring force
F_s [N]) and the weights of Eqs. 51-52, synthesizes min ||[w_e S; w_u K S]||_inf (Eq. 49) with
control.mixsyn for each plant, reduces the controllers where that does not change the loop, and
evaluates them and the paper's Eq. 53 in unit negative feedback with both plants, in continuous
time and sampled at 1 kHz (zero-order hold of plant and controller).

    eq48_printed    Eq. 48 exactly as printed (dimensionally inconsistent), times s/s:
                    G = a Ks Kt (Kp s + Ki) / (s [Kp M s^2 + (Ki M + Kp B) s + Ki B + Ks]).
    physical_fixed  the physically derived fixed-mode plant (load locked, Z_l -> inf):
                    G = Ks a Kt (Kp s + Ki) / (s [M s^2 + (B + a^2 Kt Kp) s + a^2 Kt Ki + Ks]).

Both have a pure integrator, which the H-infinity rank conditions forbid; for the synthesis only
it is moved to s = -perturb * w_b (default 1e-6 * w_b). Every evaluation uses the true plants.

Eq. 54 (the paper's 3-digit ZOH discretization of Eq. 53) is never used: its numerator
6.16 - 12.11 + 5.95 vanishes at z = 1, i.e. it has lost the DC gain of Eq. 53.

Usage:
    .venv/bin/python tools/hinf/hinf_synthesis.py                 # human-readable report
    .venv/bin/python tools/hinf/hinf_synthesis.py --json          # machine-readable report
    .venv/bin/python tools/hinf/hinf_synthesis.py --write-config config/srpar
    .venv/bin/python tools/hinf/hinf_synthesis.py --rig --write-config config/srpar   # the rig design
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import warnings
from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla
import scipy.optimize as sopt

import control as ct

# python-control 0.10 warns that augw() uses the deprecated connect(); not our concern.
warnings.filterwarnings("ignore", category=FutureWarning, module="control")
warnings.filterwarnings("ignore", category=DeprecationWarning, module="control")


# ------------------------------------------------------------------------------------------------
# Parameters (Table 1, SI) and the paper's controller
# ------------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class Params:
    n_p: float = 2.0            # N_p, belt-pulley ratio
    lead: float = 0.0025        # l [m], ballscrew lead
    j_p: float = 0.000055       # J_p [kg m^2]
    j_m: float = 0.0000138      # J_m [kg m^2]
    c_m: float = 0.00287        # C_m [N m s/rad]
    k_s: float = 320000.0       # K_s [N/m]
    k_t: float = 0.0302         # K_t [N m/A]
    k_p: float = 30.42          # EPOS velocity PI, K_p [A/(rad/s)]
    # K_i [A/rad]: Table 1 prints 1.23 "A s/rad"; read as 1.23 A/(rad ms) (claim (c) below).
    k_i: float = 1230.0
    t_s: float = 0.001          # T_s [s]
    # Weights, Eqs. 51-52
    m_s_db: float = 2.0         # M_s [dB], peak of S
    w_b: float = 10.0 * math.pi  # omega_b [rad/s]
    eps_s: float = 1e-5         # epsilon_s, maximum steady-state error
    m_u: float = 523.6          # M_u [rad/s] (5,000 rpm), w_u = 1/M_u

    @property
    def rho(self) -> float:      # [rad/m], Eq. 2
        return 2.0 * math.pi / self.lead

    @property
    def a(self) -> float:        # motor rad per metre of nut
        return self.rho * self.n_p

    @property
    def m_meq(self) -> float:    # M_meq = rho^2 (J_p + N_p^2 J_m) [kg]
        return self.rho ** 2 * (self.j_p + self.n_p ** 2 * self.j_m)

    @property
    def b_meq(self) -> float:    # B_meq = rho^2 N_p^2 C_m [N s/m]
        return self.rho ** 2 * self.n_p ** 2 * self.c_m


# Eq. 53 exactly as printed (highest power first).
EQ53_NUM = [2.78e9, 2.18e12, 6.95e13, 6.95e10]
EQ53_DEN = [1.0, 5.52e6, 3.34e11, 1.35e13, 4.3e6]
# Eq. 54 as printed, only to show why it must not be used.
EQ54_NUM = [6.16, -12.11, 5.95]
EQ54_DEN = [1.0, -1.96, 0.96, 0.0]

# Frequency grids [rad/s]: continuous loops are scanned far beyond every pole and zero of the
# controllers (the fastest is ~1e7); sampled loops up to the Nyquist frequency pi/T_s.
W_MIN, W_MAX_CT, N_GRID = 1e-8, 1e9, 24001


# ------------------------------------------------------------------------------------------------
# SISO transfer functions in zero-pole-gain form
# ------------------------------------------------------------------------------------------------

def _clean_roots(r: np.ndarray) -> np.ndarray:
    """Roots as complex, with the imaginary part of numerically real roots set to zero."""
    r = np.asarray(r, dtype=complex).ravel()
    tiny = np.abs(r.imag) <= 1e-9 * np.maximum(np.abs(r), 1e-300)
    r[tiny] = r[tiny].real
    return r[np.argsort(-np.abs(r))] if r.size else r


@dataclass
class Zpk:
    """K(s) = k * prod(s - z) / prod(s - p)."""
    z: np.ndarray
    p: np.ndarray
    k: float

    @staticmethod
    def from_poly(num, den) -> "Zpk":
        num = np.trim_zeros(np.asarray(num, float), "f")
        den = np.trim_zeros(np.asarray(den, float), "f")
        return Zpk(_clean_roots(np.roots(num)), _clean_roots(np.roots(den)), num[0] / den[0])

    def __call__(self, s):
        s = np.asarray(s, dtype=complex)
        out = np.full(s.shape, self.k, dtype=complex)
        for zz in self.z:
            out = out * (s - zz)
        for pp in self.p:
            out = out / (s - pp)
        return out

    @property
    def order(self) -> int:
        return len(self.p)

    def num(self) -> np.ndarray:
        return self.k * np.real(np.poly(self.z)) if len(self.z) else np.array([self.k])

    def den(self) -> np.ndarray:
        return np.real(np.poly(self.p)) if len(self.p) else np.array([1.0])

    def dc_gain(self) -> float:
        return float(np.real(self(0.0))) if not np.any(self.p == 0) else math.inf

    def ss(self):
        return zpk_to_ss(self)


def zpk_to_ss(g: Zpk):
    """A well-scaled real state-space realization: a cascade of first-order sections (real
    poles) and 2x2 rotation blocks (complex pairs), so that the poles stay exactly on the
    diagonal blocks and no polynomial with 1e13-spread coefficients is ever formed."""
    if len(g.z) > len(g.p):
        raise ValueError("improper transfer function")
    real_z = [x.real for x in g.z if x.imag == 0]
    cplx_z = [x for x in g.z if x.imag > 0]
    real_p = [x.real for x in g.p if x.imag == 0]
    cplx_p = [x for x in g.p if x.imag > 0]
    sections = []  # (A, B, C, D) of each section, unit gain
    for pp in cplx_p:
        zs = []
        if cplx_z:
            zz = cplx_z.pop()
            zs = [zz, np.conj(zz)]
        else:
            while real_z and len(zs) < 2:
                zs.append(real_z.pop())
        sig, om = pp.real, pp.imag
        den = np.array([1.0, -2 * sig, sig * sig + om * om])
        num = np.real(np.poly(zs)) if zs else np.array([1.0])
        num = np.concatenate([np.zeros(3 - len(num)), num])
        d = num[0]
        r1, r0 = (num - d * den)[1:]
        a = np.array([[sig, om], [-om, sig]])
        sections.append((a, np.array([[0.0], [1.0]]),
                         np.array([[(r0 + r1 * sig) / om, r1]]), np.array([[d]])))
    if cplx_z:
        raise ValueError("complex zeros without complex poles are not supported")
    for pp in real_p:
        if real_z:
            zz = real_z.pop()   # (s - z)/(s - p) = 1 + (p - z)/(s - p)
            sections.append((np.array([[pp]]), np.ones((1, 1)), np.array([[pp - zz]]),
                             np.ones((1, 1))))
        else:
            sections.append((np.array([[pp]]), np.ones((1, 1)), np.ones((1, 1)),
                             np.zeros((1, 1))))
    a = np.zeros((0, 0)); b = np.zeros((0, 1)); c = np.zeros((1, 0)); d = np.ones((1, 1))
    for (sa, sb, sc, sd) in sections:   # y = section(previous output)
        n, m = a.shape[0], sa.shape[0]
        a = np.block([[a, np.zeros((n, m))], [sb @ c, sa]])
        b = np.vstack([b, sb @ d])
        c = np.hstack([sd @ c, sc])
        d = sd @ d
    return a, b, c * g.k, d * g.k


def c2d_zoh(sys_, t):
    """Exact zero-order-hold discretization (Phi, Gamma, C, D)."""
    a, b, c, d = sys_
    n, m = b.shape
    big = np.zeros((n + m, n + m))
    big[:n, :n] = a * t
    big[:n, n:] = b * t
    e = sla.expm(big)
    return e[:n, :n], e[:n, n:], c, d


def ss_response(sys_, x):
    """C (x I - A)^-1 B + D at the points x (s for continuous, z for discrete systems)."""
    a, b, c, d = sys_
    x = np.atleast_1d(np.asarray(x, dtype=complex))
    n = a.shape[0]
    m = x[:, None, None] * np.eye(n)[None] - a[None]
    sol = np.linalg.solve(m, np.broadcast_to(b, (x.size, n, 1)))
    return (c @ sol)[:, 0, 0] + d[0, 0]


def closed_loop_poles(g, k):
    """Poles of unit negative feedback u = K(r - y), y = G u (G strictly proper)."""
    ag, bg, cg, dg = g
    ak, bk, ck, dk = k
    if np.any(dg != 0):
        raise ValueError("plant must be strictly proper")
    a = np.block([[ag - bg @ dk @ cg, bg @ ck], [-bk @ cg, ak]])
    return np.linalg.eigvals(a)


# ------------------------------------------------------------------------------------------------
# Plants and weights
# ------------------------------------------------------------------------------------------------

def plant_eq48_printed(par: Params) -> Zpk:
    """Eq. 48 as printed, K_PI = Kp + Ki/s, numerator and denominator multiplied by s."""
    a, m, b = par.a, par.m_meq, par.b_meq
    num = [a * par.k_s * par.k_t * par.k_p, a * par.k_s * par.k_t * par.k_i]
    den = [par.k_p * m, par.k_i * m + par.k_p * b, par.k_i * b + par.k_s, 0.0]
    return Zpk.from_poly(num, den)


def plant_physical_fixed(par: Params) -> Zpk:
    """Fixed mode, load locked (Z_l -> inf): the physically derived plant of the project."""
    a, m, b = par.a, par.m_meq, par.b_meq
    num = [par.k_s * a * par.k_t * par.k_p, par.k_s * a * par.k_t * par.k_i]
    den = np.polymul([1.0, 0.0],
                     [m, b + a * a * par.k_t * par.k_p, a * a * par.k_t * par.k_i + par.k_s])
    return Zpk.from_poly(num, den)


PLANTS = {"eq48_printed": plant_eq48_printed, "physical_fixed": plant_physical_fixed}


def weight_we(par: Params) -> Zpk:
    """Eq. 51: w_e = (s/10^(Ms/20) + w_b) / (s + w_b eps)."""
    return Zpk.from_poly([10 ** (-par.m_s_db / 20), par.w_b], [1.0, par.w_b * par.eps_s])


def move_integrators(g: Zpk, pole: float) -> Zpk:
    p = g.p.copy()
    p[p == 0] = pole
    return Zpk(g.z.copy(), p, g.k)


# ------------------------------------------------------------------------------------------------
# Synthesis and reduction
# ------------------------------------------------------------------------------------------------

def _ss_to_zpk(kss, w_ref: float) -> Zpk:
    """Zeros (slycot ab08nd), poles (eig) and the gain that matches K at s = j w_ref."""
    z = _clean_roots(kss.zeros())
    p = _clean_roots(np.linalg.eigvals(kss.A))
    ratio = complex(kss(1j * w_ref)) / complex(Zpk(z, p, 1.0)(1j * w_ref))
    return Zpk(z, p, ratio.real)


def synthesize(g_design: Zpk, par: Params, gamma_fixed: float | None = None):
    """control.mixsyn(G, w_e, w_u) (Eq. 49). With gamma_fixed, instead the central controller
    at that (suboptimal) gamma from the same generalized plant (control.augw + slycot sb10ad
    job=4): a cross-check that the optimal controller is not a numerical fluke."""
    # Realized from the polynomials (python-control's canonical form): sb10ad's jw-axis rank
    # tests pass with it, whereas they fail for the cascade realization of the same plant
    # (their tolerance is relative to the matrix norms, and the slow poles are ~1e-5 rad/s).
    g = ct.ss(ct.tf(g_design.num(), g_design.den()))
    we = ct.tf(weight_we(par).num(), weight_we(par).den())
    wu = ct.tf([1.0 / par.m_u], [1.0])
    if gamma_fixed is None:
        kss, _, (gamma, rcond) = ct.mixsyn(g, we, wu)
    else:
        import slycot
        p = ct.augw(g, we, wu)
        out = slycot.sb10ad(p.nstates, p.ninputs, p.noutputs, 1, 1, gamma_fixed,
                            p.A, p.B, p.C, p.D, job=4)
        kss = ct.ss(*out[1:5])
        gamma, rcond = gamma_fixed, out[9]
    kz = _ss_to_zpk(kss, par.w_b)
    w = np.logspace(-2, 4, 601)
    ss_vals = np.array([complex(kss(1j * x)) for x in w])
    mismatch = float(np.max(np.abs(kz(1j * w) / ss_vals - 1.0)))
    return kz, float(gamma), [float(x) for x in rcond], mismatch


def _grid(t_s=None):
    w_max = math.pi / t_s if t_s else W_MAX_CT
    return np.logspace(math.log10(W_MIN), math.log10(w_max), N_GRID)


def sampled_summary(g: Zpk, k: Zpk, par: Params):
    """(max |closed-loop pole|, peak |S|) of the 1 kHz loop, ZOH of plant and controller."""
    gd, kd = c2d_zoh(g.ss(), par.t_s), c2d_zoh(k.ss(), par.t_s)
    zs = np.exp(1j * _grid(par.t_s) * par.t_s)
    sens = 1.0 / (1.0 + ss_response(gd, zs) * ss_response(kd, zs))
    return float(np.max(np.abs(closed_loop_poles(gd, kd)))), float(np.max(np.abs(sens)))


def reduction_measure(g: Zpk, k_full: Zpk, k_red: Zpk) -> float:
    """||Delta T||_inf with K_red = K_full (1 + Delta), T = G K/(1 + G K) of the full loop.
    1 + G K_red = (1 + G K)(1 + Delta T): by the small-gain theorem the reduced loop stays
    stable if this is < 1, and it bounds the relative change of S (and |T_red - T| / max|S|)."""
    s = 1j * _grid()
    kf = k_full(s)
    loop = g(s) * kf
    return float(np.max(np.abs((k_red(s) / kf - 1.0) * loop / (1.0 + loop))))


def reduce_controller(g: Zpk, k: Zpk, par: Params, fast_factor: float, pz_tol: float,
                      tol: float):
    """Candidate steps, each kept only if, against the full K on the (true) design plant g,
      (i)  the continuous loop is unchanged: ||Delta T||_inf <= tol, and
      (ii) the 1 kHz ZOH loop stays stable and its peak |S| does not grow by more than tol.
    Steps:
      1. residualize (keep the DC gain) zeros and then poles faster than fast_factor * pi/T_s,
         the fastest first, as long as K stays proper. Dynamics beyond the Nyquist frequency
         cannot be realized by a 1 kHz controller anyway, and a ZOH discretization turns them
         into artefacts (a fast pole becomes a one-sample delay, a lead zero above Nyquist is
         lost), which is what (ii) guards;
      2. cancel pole/zero pairs closer than pz_tol (relative), keeping the DC gain."""
    w_fast = fast_factor * math.pi / par.t_s
    z, p, gain = list(k.z), list(k.p), k.k
    steps, refused = [], []
    _, s_full = sampled_summary(g, k, par)

    def attempt(nz, np_, ng, what):
        nonlocal z, p, gain
        if len(nz) > len(np_):
            refused.append(what + " (would make K improper)")
            return
        cand = Zpk(np.array(nz, complex), np.array(np_, complex), ng)
        m = reduction_measure(g, k, cand)
        zmax, s_red = sampled_summary(g, cand, par)
        info = (f"||Delta T||_inf = {m:.2e}, 1 kHz: max|z| {zmax:.9f}, "
                f"peak|S| {s_full:.4f} -> {s_red:.4f}")
        if m <= tol and zmax < 1.0 and s_red <= (1.0 + tol) * s_full:
            z, p, gain = nz, np_, ng
            steps.append(f"{what}: {info}")
        else:
            refused.append(f"{what} ({info})")

    for zz in sorted([x for x in z if abs(x) > w_fast and x.imag >= 0], key=lambda x: -abs(x)):
        pair = [zz, np.conj(zz)] if zz.imag > 0 else [zz]
        ng = gain * float(np.real(np.prod([-x for x in pair])))
        nz = [x for x in z if not any(x == y for y in pair)]
        attempt(nz, p, ng, f"residualize zero {_fmt_root(zz)}")
    for pp in sorted([x for x in p if abs(x) > w_fast and x.imag >= 0], key=lambda x: -abs(x)):
        pair = [pp, np.conj(pp)] if pp.imag > 0 else [pp]
        ng = gain / float(np.real(np.prod([-x for x in pair])))
        np_ = [x for x in p if not any(x == y for y in pair)]
        attempt(z, np_, ng, f"residualize pole {_fmt_root(pp)}")
    tried = set()
    while True:   # nearest real pole/zero pair first, each pair tried once
        cands = [(abs(zz - pp) / abs(pp), zz, pp) for zz in z for pp in p
                 if zz.imag == 0 and pp.imag == 0 and pp != 0
                 and abs(zz - pp) <= pz_tol * abs(pp) and (zz, pp) not in tried]
        if not cands:
            break
        _, zz, pp = min(cands, key=lambda c: c[0])
        tried.add((zz, pp))
        attempt([x for x in z if x != zz], [x for x in p if x != pp], gain * (zz / pp).real,
                f"cancel zero/pole {_fmt_root(zz)}/{_fmt_root(pp)}")
    red = Zpk(np.array(z, complex), np.array(p, complex), float(np.real(gain)))
    return red, steps, refused


# ------------------------------------------------------------------------------------------------
# Loop analysis
# ------------------------------------------------------------------------------------------------

def _refine_max(f, w, vals):
    """Refine the grid maximum of f(w) by a bounded scalar search in log w."""
    i = int(np.argmax(vals))
    lo, hi = math.log10(w[max(i - 1, 0)]), math.log10(w[min(i + 1, len(w) - 1)])
    if hi <= lo:
        return float(vals[i]), float(w[i])
    res = sopt.minimize_scalar(lambda x: -f(10 ** x), bounds=(lo, hi), method="bounded",
                               options={"xatol": 1e-10})
    if -res.fun > vals[i]:
        return float(-res.fun), float(10 ** res.x)
    return float(vals[i]), float(w[i])


def _margins(lfun, w):
    """Gain crossovers with phase margins; phase crossovers (arg L = -180 deg) with gain
    margins. lfun(w) -> L(jw) (or L(e^{jwT})), vectorized."""
    lv = lfun(w)
    mag = np.abs(lv)
    out = {"crossovers": [], "phase_crossovers": []}
    lm = np.log(mag)
    for i in np.nonzero(np.sign(lm[:-1]) * np.sign(lm[1:]) < 0)[0]:
        wc = sopt.brentq(lambda x: math.log(abs(lfun(np.array([10 ** x]))[0])),
                         math.log10(w[i]), math.log10(w[i + 1]), xtol=1e-13)
        wc = 10 ** wc
        lc = lfun(np.array([wc]))[0]
        pm = math.degrees(math.atan2(lc.imag, lc.real)) + 180.0   # in (0, 360]
        pm = pm - 360.0 if pm > 180.0 else pm
        out["crossovers"].append({"w": wc, "pm_deg": pm})
    im = lv.imag
    for i in np.nonzero((np.sign(im[:-1]) * np.sign(im[1:]) < 0)
                        & ((lv.real[:-1] < 0) | (lv.real[1:] < 0)))[0]:
        wp = 10 ** sopt.brentq(lambda x: lfun(np.array([10 ** x]))[0].imag,
                               math.log10(w[i]), math.log10(w[i + 1]), xtol=1e-13)
        lp = lfun(np.array([wp]))[0]
        if lp.real < 0:
            out["phase_crossovers"].append({"w": wp, "gm_db": -20 * math.log10(abs(lp))})
    if lv[-1].real < 0 and abs(lv[-1].imag) <= 1e-9 * abs(lv[-1]):   # e.g. at Nyquist
        out["phase_crossovers"].append({"w": float(w[-1]), "gm_db": -20 * math.log10(mag[-1])})
    ups = [p["gm_db"] for p in out["phase_crossovers"] if p["gm_db"] > 0]
    downs = [p["gm_db"] for p in out["phase_crossovers"] if p["gm_db"] <= 0]
    out["gm_db"] = min(ups) if ups else math.inf            # gain increase margin
    out["gm_lower_db"] = max(downs) if downs else -math.inf  # gain reduction margin
    pms = [c["pm_deg"] for c in out["crossovers"]]
    out["pm_deg"] = min(pms) if pms else math.inf
    out["wc"] = max(c["w"] for c in out["crossovers"]) if pms else None
    return out


def analyze_loop(g: Zpk, k: Zpk, par: Params) -> dict:
    """Unit negative feedback, u = K (r - F_s), in continuous time and at 1/T_s with the plant
    and the controller each discretized by ZOH: stability, margins, crossover, peak |S|,
    peak |K S| and (continuous) the design objective ||[w_e S; w_u K S]||_inf of Eqs. 49-50."""
    we = weight_we(par)
    gs, ks = g.ss(), k.ss()
    gd, kd = c2d_zoh(gs, par.t_s), c2d_zoh(ks, par.t_s)

    def zt(w):
        return np.exp(1j * np.atleast_1d(w) * par.t_s)

    modes = {   # name: (grid, K(w), L(w), closed-loop poles)
        "continuous": (_grid(), lambda w: k(1j * np.atleast_1d(w)),
                       lambda w: g(1j * np.atleast_1d(w)) * k(1j * np.atleast_1d(w)),
                       closed_loop_poles(gs, ks)),
        "sampled": (_grid(par.t_s), lambda w: ss_response(kd, zt(w)),
                    lambda w: ss_response(gd, zt(w)) * ss_response(kd, zt(w)),
                    closed_loop_poles(gd, kd)),
    }
    res = {}
    for name, (grid, kf, lf, poles) in modes.items():
        d = {}
        if name == "continuous":
            d["max_real_pole"] = float(np.max(poles.real))
            d["stable"] = bool(d["max_real_pole"] < 0)
        else:
            d["max_abs_pole"] = float(np.max(np.abs(poles)))
            d["stable"] = bool(d["max_abs_pole"] < 1)
        d.update(_margins(lf, grid))
        d["K_at_wc"] = float(np.abs(kf(d["wc"]))[0]) if d["wc"] else None

        def s_mag(w, lf=lf):
            return np.abs(1.0 / (1.0 + lf(w)))

        def ks_mag(w, lf=lf, kf=kf):
            return np.abs(kf(w) / (1.0 + lf(w)))

        def n_mag(w, lf=lf, kf=kf):   # Eq. 50
            sens = 1.0 / (1.0 + lf(w))
            return np.sqrt(np.abs(we(1j * np.atleast_1d(w)) * sens) ** 2
                           + np.abs(kf(w) * sens / par.m_u) ** 2)

        funcs = {"peak_S": s_mag, "peak_KS": ks_mag}
        if name == "continuous":
            funcs["mixsens_norm"] = n_mag
        for key, f in funcs.items():
            d[key], d["w_" + key] = _refine_max(lambda w, f=f: float(f(w)[0]), grid, f(grid))
        d["peak_S_db"] = 20 * math.log10(d["peak_S"])
        res[name] = d
    return res


# ------------------------------------------------------------------------------------------------
# Claims
# ------------------------------------------------------------------------------------------------

def claim_c(par: Params) -> dict:
    """Does Eq. 53's denominator have a root at -K_i/K_p? Tolerance: first-order worst case of
    the printed rounding, +-0.5 in the third significant digit of each coefficient (the
    leading 1 is exact): |dr| <= sum_i |r|^(n-i) |dc_i| / |P'(r)|."""
    den = np.array(EQ53_DEN)
    roots = np.roots(den).real     # all real
    n = len(den) - 1
    half = np.array([0.0] + [0.5 * 10 ** (math.floor(math.log10(abs(c))) - 2) for c in den[1:]])

    def test(target):
        r = float(roots[np.argmin(np.abs(roots - target))])
        bound = float(sum(abs(r) ** (n - i) * half[i] for i in range(n + 1))
                      / abs(np.polyval(np.polyder(den), r)))
        return r, bound, bool(abs(r - target) <= bound)

    target = -par.k_i / par.k_p
    r, bound, holds = test(target)
    printed = -1.23 / par.k_p   # Table 1 as printed, K_i = 1.23 A/rad
    r2, bound2, holds2 = test(printed)
    return {"root": r, "minus_ki_over_kp": target, "difference": r - target,
            "rounding_bound": bound, "holds": holds,
            "printed_ki_1_23_target": printed, "printed_ki_nearest_root": r2,
            "printed_ki_rounding_bound": bound2, "printed_ki_holds": holds2,
            "den_roots": sorted(float(x) for x in roots)}


def zoh_eq53_vs_eq54(par: Params) -> dict:
    """ZOH of Eq. 53 at T_s, to show that Eq. 54 is its 3-digit print (the paper used ZOH)."""
    kd = c2d_zoh(Zpk.from_poly(EQ53_NUM, EQ53_DEN).ss(), par.t_s)
    tf = ct.tf(ct.ss(*kd, dt=par.t_s))
    num, den = np.asarray(tf.num[0][0], float), np.asarray(tf.den[0][0], float)
    num, den = num / den[0], den / den[0]
    return {"num": [float(x) for x in num], "den": [float(x) for x in den],
            "eq54_num": EQ54_NUM, "eq54_den": EQ54_DEN}


# ------------------------------------------------------------------------------------------------
# Driver
# ------------------------------------------------------------------------------------------------

def _fmt_root(x) -> str:
    x = complex(x)
    return f"{x.real:.6g}" if x.imag == 0 else f"{x.real:.6g}{x.imag:+.6g}j"


def _roots_json(r):
    return [float(x.real) if x.imag == 0 else [float(x.real), float(x.imag)]
            for x in sorted(r, key=lambda x: (x.real, x.imag))]


def _zpk_json(k: Zpk) -> dict:
    return {"order": k.order, "zeros": _roots_json(k.z), "poles": _roots_json(k.p),
            "gain_k": k.k, "dc_gain": k.dc_gain(), "num": [float(x) for x in k.num()],
            "den": [float(x) for x in k.den()]}


def run(par: Params, perturb: float = 1e-6, fast_factor: float = 10.0, pz_tol: float = 0.01,
        reduce_tol: float = 0.01, subopt: float = 1.02) -> dict:
    """Everything the report prints. Controllers are evaluated with the true plants."""
    rep = {"parameters": {"rho": par.rho, "a": par.a, "M_meq": par.m_meq, "B_meq": par.b_meq,
                          "K_p": par.k_p, "K_i": par.k_i, "K_s": par.k_s, "K_t": par.k_t,
                          "T_s": par.t_s},
           "weights": {"M_s_db": par.m_s_db, "w_b": par.w_b, "eps_s": par.eps_s, "M_u": par.m_u,
                       "we_hf": 10 ** (-par.m_s_db / 20)},
           # S -> 1 at high frequency for any strictly proper plant, so
           # ||w_e S||_inf >= |w_e(inf)| = 10^(-Ms/20) for every controller.
           "gamma_lower_bound": 10 ** (-par.m_s_db / 20),
           "eq54_num_at_z1": float(np.polyval(EQ54_NUM, 1.0)),
           "plants": {}, "controllers": {}, "loops": [], "hotness": {}}
    plants = {n: f(par) for n, f in PLANTS.items()}
    p0 = -perturb * par.w_b
    for n, g in plants.items():
        rep["plants"][n] = {**_zpk_json(g), "synthesis_integrator_moved_to": p0}

    ctrls = {"hinf_paper": Zpk.from_poly(EQ53_NUM, EQ53_DEN)}
    rep["controllers"]["hinf_paper"] = {**_zpk_json(ctrls["hinf_paper"]),
                                        "design_plant": "eq48_printed", "source": "Eq. 53"}
    for n, g in plants.items():
        gp = move_integrators(g, p0)
        kfull, gamma, rcond, mism = synthesize(gp, par)
        kred, steps, refused = reduce_controller(g, kfull, par, fast_factor, pz_tol, reduce_tol)
        ksub, gsub, _, _ = synthesize(gp, par, gamma_fixed=subopt * gamma)
        ksub_red, _, _ = reduce_controller(g, ksub, par, fast_factor, pz_tol, reduce_tol)
        tag = f"syn_{n}"
        ctrls[tag + "_full"], ctrls[tag] = kfull, kred
        w_lo = np.logspace(-3, math.log10(10 * par.w_b), 300)
        w_hi = np.logspace(-3, math.log10(math.pi / par.t_s), 400)
        rep["controllers"][tag] = {
            "design_plant": n, "source": "control.mixsyn",
            "gamma": gamma, "rcond": rcond, "zpk_vs_ss_mismatch": mism,
            "full": _zpk_json(kfull), "reduced": _zpk_json(kred),
            "reduction_steps": steps, "reduction_refused": refused,
            "reduction_measure": reduction_measure(g, kfull, kred),
            "suboptimal_check": {
                "gamma": gsub, "reduced": _zpk_json(ksub_red),
                "max_rel_diff_up_to_10wb":
                    float(np.max(np.abs(ksub_red(1j * w_lo) / kred(1j * w_lo) - 1))),
                "max_rel_diff_up_to_nyquist":
                    float(np.max(np.abs(ksub_red(1j * w_hi) / kred(1j * w_hi) - 1)))}}
    for cn, k in ctrls.items():
        for pn, g in plants.items():
            rep["loops"].append({"controller": cn, "plant": pn, **analyze_loop(g, k, par)})

    def loop(cn, pn):
        return next(l for l in rep["loops"] if l["controller"] == cn and l["plant"] == pn)

    w_nyq = math.pi / par.t_s
    for pn in plants:
        ks = ctrls[f"syn_{pn}"]
        wc = loop(f"syn_{pn}", pn)["continuous"]["wc"]
        kp = ctrls["hinf_paper"]
        rep["hotness"][pn] = {
            "w_c_synthesized_loop": wc,
            "K53_at_wc": float(abs(kp(1j * wc))), "Ksyn_at_wc": float(abs(ks(1j * wc))),
            "ratio_at_wc": float(abs(kp(1j * wc) / ks(1j * wc))),
            "K53_at_nyquist": float(abs(kp(1j * w_nyq))),
            "Ksyn_at_nyquist": float(abs(ks(1j * w_nyq))),
            "ratio_at_nyquist": float(abs(kp(1j * w_nyq) / ks(1j * w_nyq))),
            "w_c_K53_loop": loop("hinf_paper", pn)["continuous"]["wc"]}
    rep["claim_c"] = claim_c(par)
    rep["zoh_eq53"] = zoh_eq53_vs_eq54(par)
    rep["claim_a_ratio_at_wc"] = rep["hotness"]["eq48_printed"]["ratio_at_wc"]
    rep["claim_b_K53_eq48_sampled_max_abs_pole"] = \
        loop("hinf_paper", "eq48_printed")["sampled"]["max_abs_pole"]
    rep["_zpk"] = ctrls   # internal (not serialized)
    return rep


# ------------------------------------------------------------------------------------------------
# Output
# ------------------------------------------------------------------------------------------------

def _yaml_float(x: float) -> str:
    """repr() (shortest round-trip form); a '.' is added to exponent forms such as '1e-05' so that
    YAML 1.1 readers (PyYAML) see a float, not a string. yaml-cpp reads both."""
    s = repr(float(x))
    if ("e" in s or "E" in s) and "." not in s:
        m, e = s.lower().split("e")
        s = f"{m}.0e{e}"
    return s


def yaml_text(name: str, plant: str, num, den, comments, output_limit: float) -> str:
    lines = ["# H-infinity force controller K_c(s): force error [N] -> motor velocity command [rad/s]."]
    lines += [f"# {c}" for c in comments]
    lines += [f"name: {name}",
              f"{'plant: ' + plant:27s} # the design plant",
              "continuous:",
              "  num: [" + ", ".join(_yaml_float(x) for x in num) + "]",
              "  den: [" + ", ".join(_yaml_float(x) for x in den) + "]",
              f"{'output_limit: ' + _yaml_float(output_limit):27s} # M_u [rad/s]"]
    return "\n".join(lines) + "\n"


def synthesized_polynomials(rep: dict):
    """num, den (monic) of the shipped controller: the reduced one designed on physical_fixed."""
    k = rep["_zpk"]["syn_physical_fixed"]
    den = k.den()
    return [float(x) for x in k.num() / den[0]], [float(x) for x in den / den[0]]


def config_files(rep: dict, par: Params) -> dict:
    """{file name: text} of hinf_paper.yaml (Eq. 53 verbatim) and hinf_synthesized.yaml."""
    paper_loop = next(l for l in rep["loops"]
                      if l["controller"] == "hinf_paper" and l["plant"] == "eq48_printed")
    syn = rep["controllers"]["syn_physical_fixed"]
    num, den = synthesized_polynomials(rep)
    p0 = rep["plants"]["physical_fixed"]["synthesis_integrator_moved_to"]
    return {
        "hinf_paper.yaml": yaml_text(
            "hinf_paper", "eq48_printed", EQ53_NUM, EQ53_DEN,
            ["Eq. 53 of Jutinico et al. 2017, printed coefficients kept exactly; designed there on Eq. 48.",
             f"gamma not printed; ||[w_e S; w_u K S]||_inf = "
             f"{paper_loop['continuous']['mixsens_norm']:.4f} on eq48_printed, unstable with it at 1 kHz."],
            par.m_u),
        "hinf_synthesized.yaml": yaml_text(
            "hinf_synthesized", "physical_fixed", num, den,
            [f"tools/hinf/hinf_synthesis.py: control.mixsyn (Eqs. 49-52) on physical_fixed, "
             f"gamma = {syn['gamma']:.6f};",
             f"plant integrator moved to {p0:.4g} for the synthesis; reduced from order "
             f"{syn['full']['order']} to {syn['reduced']['order']} (loop change ||Delta T||_inf = "
             f"{syn['reduction_measure']:.1e})."],
            par.m_u)}


def _clean_json(x):
    if isinstance(x, dict):
        return {k: _clean_json(v) for k, v in x.items() if not k.startswith("_")}
    if isinstance(x, (list, tuple)):
        return [_clean_json(v) for v in x]
    if isinstance(x, (np.floating, float)):
        x = float(x)
        return x if math.isfinite(x) else ("inf" if x > 0 else "-inf")
    if isinstance(x, np.bool_):
        return bool(x)
    return x


def _roots_str(r) -> str:
    return "[" + ", ".join(f"{x:.6g}" if not isinstance(x, list) else f"{x[0]:.6g}{x[1]:+.6g}j"
                           for x in r) + "]"


def text_report(rep: dict) -> str:
    o = []
    pr, wt = rep["parameters"], rep["weights"]
    o.append("H-infinity force control of the SRPAR (Jutinico et al. 2017, Sec. 3.2)")
    o.append(f"  rho = {pr['rho']:.6g} rad/m, a = rho N_p = {pr['a']:.6g}, M_meq = {pr['M_meq']:.6g} kg, "
             f"B_meq = {pr['B_meq']:.6g} N s/m, K_i/K_p = {pr['K_i'] / pr['K_p']:.6g} rad/s")
    o.append(f"  w_e: M_s = {wt['M_s_db']} dB, w_b = {wt['w_b']:.6g} rad/s, eps = {wt['eps_s']}; "
             f"w_u = 1/{wt['M_u']}")
    o.append(f"  lower bound on gamma for any controller: |w_e(inf)| = 10^(-Ms/20) = "
             f"{rep['gamma_lower_bound']:.6f} (S -> 1 at high frequency)")
    o.append(f"  Eq. 54 numerator at z = 1: {rep['eq54_num_at_z1']:.3g} (DC gain lost; never used)")
    zd = rep["zoh_eq53"]
    o.append("  ZOH of Eq. 53 at T_s (full precision, what Eq. 54 prints to 3 digits): num "
             + _roots_str(zd["num"]) + ", den " + _roots_str(zd["den"]))
    o.append("\nPlants (true, used for every evaluation):")
    for n, p in rep["plants"].items():
        o.append(f"  {n}: zeros {_roots_str(p['zeros'])}, poles {_roots_str(p['poles'])}, "
                 f"k = {p['gain_k']:.6g}")
    p0 = next(iter(rep["plants"].values()))["synthesis_integrator_moved_to"]
    o.append(f"  NOTE: for the synthesis only, the plant integrator (s = 0) is moved to s = {p0:.4g} "
             f"(= -1e-6 w_b by default);\n        w_e's near-integrator is already at -w_b eps = "
             f"{-wt['w_b'] * wt['eps_s']:.4g}.")
    o.append("\nControllers:")
    kp = rep["controllers"]["hinf_paper"]
    o.append(f"  hinf_paper (Eq. 53): zeros {_roots_str(kp['zeros'])}\n"
             f"      poles {_roots_str(kp['poles'])}, DC gain {kp['dc_gain']:.6g}, "
             f"k = {kp['gain_k']:.4g}")
    for n in rep["plants"]:
        c = rep["controllers"][f"syn_{n}"]
        o.append(f"  syn_{n}: control.mixsyn gamma = {c['gamma']:.7f} "
                 f"(bound {rep['gamma_lower_bound']:.7f}), rcond {['%.1e' % x for x in c['rcond']]}, "
                 f"zpk vs solver ss mismatch {c['zpk_vs_ss_mismatch']:.1e} (0.01..1e4 rad/s)")
        f, r = c["full"], c["reduced"]
        o.append(f"      full (order {f['order']}): zeros {_roots_str(f['zeros'])}\n"
                 f"          poles {_roots_str(f['poles'])}, DC gain {f['dc_gain']:.6g}")
        for s in c["reduction_steps"]:
            o.append(f"      reduction: {s}")
        for s in c["reduction_refused"]:
            o.append(f"      not done:  {s}")
        o.append(f"      reduced (order {r['order']}): zeros {_roots_str(r['zeros'])}, poles "
                 f"{_roots_str(r['poles'])}, DC gain {r['dc_gain']:.6g}, k = {r['gain_k']:.6g}\n"
                 f"          num {r['num']}, den {r['den']}")
        sc = c["suboptimal_check"]
        o.append(f"      cross-check, central controller at gamma = {sc['gamma']:.5f} reduced the same way: "
                 f"zeros {_roots_str(sc['reduced']['zeros'])}, poles {_roots_str(sc['reduced']['poles'])}; "
                 f"max |K_sub/K - 1| 1e-3..10 w_b: {sc['max_rel_diff_up_to_10wb']:.2e}, "
                 f"1e-3..pi/T_s: {sc['max_rel_diff_up_to_nyquist']:.2e}")
    o.append("\nLoops (unit negative feedback; 'sampled' = ZOH of plant and controller at 1 kHz; "
             "margins from L(jw) / L(e^jwT)):")
    o.append(f"  {'controller':26s} {'plant':15s} {'':4s} {'stable':6s} {'pole':>12s} {'w_c':>9s} "
             f"{'|K|wc':>8s} {'PM':>7s} {'GM':>8s} {'GMlow':>8s} {'|S|pk':>7s} {'|KS|pk':>9s} {'N_inf':>8s}")
    for l in rep["loops"]:
        for mode in ("continuous", "sampled"):
            d = l[mode]
            pole = (f"Re {d['max_real_pole']:.3g}" if mode == "continuous"
                    else f"|z| {d['max_abs_pole']:.9f}")
            wc = f"{d['wc']:.4g}" if d["wc"] else "-"
            kwc = f"{d['K_at_wc']:.4g}" if d["wc"] else "-"
            gm = f"{d['gm_db']:.2f}" if math.isfinite(d["gm_db"]) else "inf"
            gml = f"{d['gm_lower_db']:.2f}" if math.isfinite(d["gm_lower_db"]) else "-"
            ns = f"{d['mixsens_norm']:.4f}" if "mixsens_norm" in d else ""
            o.append(f"  {l['controller']:26s} {l['plant']:15s} {mode[:4]:4s} "
                     f"{'yes' if d['stable'] else 'NO':6s} {pole:>12s} {wc:>9s} {kwc:>8s} {d['pm_deg']:7.2f} "
                     f"{gm:>8s} {gml:>8s} {d['peak_S']:7.3f} {d['peak_KS']:9.4g} {ns:>8s}")
    o.append(f"  (w_c [rad/s], |K|wc = |K| there, PM [deg], GM/GMlow [dB] (gain increase/reduction margin), "
             f"|KS|pk [rad/s per N] vs 1/w_u = {wt['M_u']}, N_inf = ||[w_e S; w_u K S]||_inf)")
    o.append("\nHotness: |K53(jw)| / |K_syn(jw)| at the synthesized loop's crossover w_c, and at the "
             "Nyquist frequency pi/T_s (the highest frequency a 1 kHz loop sees):")
    for n, h in rep["hotness"].items():
        o.append(f"  {n}: w_c = {h['w_c_synthesized_loop']:.4g} rad/s: |K53| = {h['K53_at_wc']:.4g}, "
                 f"|K_syn| = {h['Ksyn_at_wc']:.4g}, ratio {h['ratio_at_wc']:.1f}; at Nyquist: "
                 f"{h['K53_at_nyquist']:.4g} / {h['Ksyn_at_nyquist']:.4g} = {h['ratio_at_nyquist']:.1f}; "
                 f"K53's own crossover on this plant {h['w_c_K53_loop']:.4g} rad/s")
    c = rep["claim_c"]
    o.append("\nClaims:")
    o.append(f"  (a) re-synthesis on Eq. 48 is ~90x cooler: ratio at w_c = {rep['claim_a_ratio_at_wc']:.1f}")
    o.append(f"  (b) Eq. 53 with Eq. 48 at 1 kHz unstable: max |z| = "
             f"{rep['claim_b_K53_eq48_sampled_max_abs_pole']:.4f} -> "
             f"{'TRUE' if rep['claim_b_K53_eq48_sampled_max_abs_pole'] >= 1 else 'FALSE'}")
    o.append(f"  (c) Eq. 53 denominator root {c['root']:.5f} vs -K_i/K_p = {c['minus_ki_over_kp']:.5f}: "
             f"difference {c['difference']:.4f}, printed-rounding bound +-{c['rounding_bound']:.3f} -> "
             f"{'TRUE' if c['holds'] else 'FALSE'}\n      with K_i = 1.23 as printed (-K_i/K_p = "
             f"{c['printed_ki_1_23_target']:.4g}) the nearest root is {c['printed_ki_nearest_root']:.4g} "
             f"(bound +-{c['printed_ki_rounding_bound']:.1e}) -> "
             f"{'TRUE' if c['printed_ki_holds'] else 'FALSE'}")
    return "\n".join(o)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--json", action="store_true", help="machine-readable report on stdout")
    ap.add_argument("--write-config", metavar="DIR",
                    help="write hinf_paper.yaml and hinf_synthesized.yaml into DIR")
    ap.add_argument("--perturb", type=float, default=1e-6,
                    help="plant integrator moved to -PERTURB*w_b for the synthesis (default 1e-6)")
    ap.add_argument("--fast-factor", type=float, default=10.0,
                    help="residualize controller dynamics faster than FACTOR*pi/T_s (default 10)")
    ap.add_argument("--pz-tol", type=float, default=0.01,
                    help="relative distance of pole/zero pairs to cancel (default 0.01)")
    ap.add_argument("--reduce-tol", type=float, default=0.01,
                    help="accept a reduction step if ||Delta T||_inf <= this (default 0.01)")
    ap.add_argument("--rig", action="store_true",
                    help="the rig design instead (hinf_rig.py: velocity-source plant of every mode, "
                         "the command delay, the rig's weights; writes hinf_rig.yaml)")
    args = ap.parse_args(argv)

    if args.rig:
        import hinf_rig   # noqa: PLC0415 - only the rig design needs it (and its YAML files)
        rep = hinf_rig.run_rig()
        if args.write_config:
            os.makedirs(args.write_config, exist_ok=True)
            path = os.path.join(args.write_config, "hinf_rig.yaml")
            with open(path, "w", encoding="utf-8") as f:
                f.write(hinf_rig.rig_config_text(rep, Params().m_u))
            rep["written"] = [path]
        if args.json:
            print(json.dumps(_clean_json(rep), indent=1))
        else:
            print(hinf_rig.rig_text_report(rep))
            if args.write_config:
                print("\nwrote " + ", ".join(rep["written"]))
        return 0

    par = Params()
    rep = run(par, perturb=args.perturb, fast_factor=args.fast_factor, pz_tol=args.pz_tol,
              reduce_tol=args.reduce_tol)
    if args.write_config:
        os.makedirs(args.write_config, exist_ok=True)
        for fname, text in config_files(rep, par).items():
            with open(os.path.join(args.write_config, fname), "w", encoding="utf-8") as f:
                f.write(text)
        rep["written"] = sorted(os.path.join(args.write_config, f) for f in config_files(rep, par))
    if args.json:
        print(json.dumps(_clean_json(rep), indent=1))
    else:
        print(text_report(rep))
        if args.write_config:
            print("\nwrote " + ", ".join(rep["written"]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
