#!/usr/bin/env python3
"""Checks of tools/hinf/hinf_synthesis.py. A plain script (pytest is not in the venv):

    .venv/bin/python tools/hinf/test_hinf_synthesis.py

Runs every test_* function, prints PASS/FAIL per test and exits non-zero on any failure.
Runtime: the two synthesis runs of Sec. 3.2 (~10 s) and the rig design (~20 s).
"""

from __future__ import annotations

import contextlib
import io
import os
import sys
import tempfile
import traceback

import numpy as np
import yaml

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import hinf_synthesis as hs  # noqa: E402
import hinf_rig as hr  # noqa: E402

REPO = os.path.abspath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
PAR = hs.Params()
REP = hs.run(PAR)   # shared by all tests (one synthesis)
SPEC = hr.RigSpec()
RIG = hr.run_rig(SPEC)   # the rig design, shared likewise
RIG_PLANT = hr.load_rig_plant()


def _loop(controller, plant):
    return next(l for l in REP["loops"] if l["controller"] == controller and l["plant"] == plant)


def _same_controller(committed, fresh, name):
    """A committed K(s) is the one the synthesis gives here: the same order, and the same
    frequency response to 1e-3 (0.009 dB, 0.06 deg) from 0.1 rad/s to the 1 kHz loop's Nyquist
    frequency. Not the coefficients: mixsyn works at rcond ~1e-10 and is not reproducible to
    the last digits across LAPACK builds. The weak spot is the nearly cancelled pole-zero pair
    near -3e-5 rad/s: on an AMD EPYC with this OpenBLAS it lands 2 % (synthesized) and 16 %
    (rig, the constant numerator term) away from where the committing Intel machine put it,
    which shows only below 0.01 rad/s (a 1,000 s time constant, beyond any session); above
    0.1 rad/s the two differ by 7e-6 and 1.1e-4 (measured). A real design change moves the
    response by far more (a 10 % weight change moves it by > 1 % at the crossover)."""
    for key in ("num", "den"):
        assert len(committed[key]) == len(fresh[key]), (name, key)
    w = np.logspace(-1, np.log10(np.pi / 1e-3), 2000)
    s = 1j * w
    k_c = np.polyval(committed["num"], s) / np.polyval(committed["den"], s)
    k_f = np.polyval(fresh["num"], s) / np.polyval(fresh["den"], s)
    rel = float(np.max(np.abs(k_c / k_f - 1.0)))
    assert rel < 1e-3, (name, rel)


def test_synthesized_stabilizes_physical_fixed_at_1khz():
    # The shipped (reduced) controller and the full mixsyn one, with the TRUE plant (integrator
    # at s = 0), ZOH of plant and controller at 1 kHz, unit negative feedback.
    for name in ("syn_physical_fixed", "syn_physical_fixed_full"):
        l = _loop(name, "physical_fixed")
        assert l["continuous"]["stable"], (name, l["continuous"]["max_real_pole"])
        assert l["sampled"]["stable"], (name, l["sampled"]["max_abs_pole"])
        assert l["sampled"]["max_abs_pole"] < 1.0
    d = _loop("syn_physical_fixed", "physical_fixed")["sampled"]
    # Eq. 51 asks for a peak |S| of at most M_s = 2 dB; the sampled loop must still meet it,
    # with the classical margins of a well-damped loop.
    assert d["peak_S_db"] < PAR.m_s_db, d["peak_S_db"]
    assert d["pm_deg"] > 60.0, d["pm_deg"]
    assert d["gm_db"] > 20.0, d["gm_db"]
    # crossover ~ 10^(Ms/20) w_b = 39.55 rad/s (the optimum makes |w_e S| flat, S = gamma/w_e)
    assert abs(d["wc"] / (10 ** (PAR.m_s_db / 20) * PAR.w_b) - 1) < 0.01, d["wc"]


def test_the_readme_figures_of_the_paper_and_shipped_controllers():
    # The figures docs/errata.md quotes (paper 1, "H-infinity"), each to the digits it
    # prints: a deterministic synthesis and loop analysis, so the tolerances are only the
    # printed rounding (plus solver noise far below it).
    d = _loop("syn_physical_fixed", "physical_fixed")["sampled"]
    assert abs(d["pm_deg"] - 88.8) < 0.1, d["pm_deg"]          # "PM 89 deg" (88.8)
    assert abs(d["gm_db"] - 34.6) < 0.1, d["gm_db"]            # "GM 35 dB" (34.6)
    assert abs(10 ** (d["peak_S_db"] / 20) - 1.020) < 0.0005, d["peak_S_db"]  # "peak |S| 1.02"
    n53 = _loop("hinf_paper", "eq48_printed")["continuous"]["mixsens_norm"]
    assert abs(n53 - 1.248) < 0.0005, n53                       # "Eq. 53 scores 1.248"
    n = _loop("syn_physical_fixed", "physical_fixed")["continuous"]["mixsens_norm"]
    assert abs(n - 0.7955) < 0.00005, n                         # "0.795 is reachable"
    ratio = REP["hotness"]["eq48_printed"]["ratio_at_wc"]
    assert abs(ratio - 90.6) < 0.05, ratio                      # "90x hotter at the crossover"
    z = _loop("hinf_paper", "eq48_printed")["sampled"]["max_abs_pole"]
    assert abs(z - 1.1812) < 0.00005, z                         # "unstable (|z| = 1.18)"


def test_gamma_bound():
    # Lower bound, exact for every controller: S -> 1 at high frequency (strictly proper G), so
    # ||w_e S||_inf >= |w_e(inf)| = 10^(-Ms/20). The optimum makes |w_e S| flat at that level;
    # w_u only matters far above the crossover, where K ~ s/G has to roll off (|K S| there is
    # < 20 rad/s/N against gamma * M_u ~ 416). That costs 0.012 % on physical_fixed and 0.11 %
    # on eq48_printed (relative degree 2 up to infinity); both gaps shrink ~10x per 10x M_u.
    # So: physical_fixed within 0.1 % of the bound; eq48_printed only below 1 (specs met).
    lb = REP["gamma_lower_bound"]
    assert abs(lb - 10 ** (-PAR.m_s_db / 20)) < 1e-15
    g = REP["controllers"]["syn_physical_fixed"]["gamma"]
    assert lb * (1 - 1e-9) <= g <= 1.001 * lb, (g, lb)
    g48 = REP["controllers"]["syn_eq48_printed"]["gamma"]
    assert lb * (1 - 1e-9) <= g48 < 1.0, g48
    # The shipped reduced controller on the TRUE plant: within the reduction tolerance (1 %, a
    # bound on the relative change of S) of the bound, and below 1.
    n = _loop("syn_physical_fixed", "physical_fixed")["continuous"]["mixsens_norm"]
    assert n <= 1.01 * lb and n < 1.0, n
    # peak |K S| far below 1/w_u = M_u, as said above
    assert _loop("syn_physical_fixed_full", "physical_fixed")["continuous"]["peak_KS"] < 0.05 * PAR.m_u


def test_yaml_round_trip():
    with tempfile.TemporaryDirectory() as tmp:
        with contextlib.redirect_stdout(io.StringIO()):
            assert hs.main(["--write-config", tmp]) == 0
        files = {f: yaml.safe_load(open(os.path.join(tmp, f), encoding="utf-8"))
                 for f in ("hinf_paper.yaml", "hinf_synthesized.yaml")}
        texts = {f: open(os.path.join(tmp, f), encoding="utf-8").read() for f in files}
    num, den = hs.synthesized_polynomials(REP)
    expect = {"hinf_paper.yaml": ("hinf_paper", "eq48_printed", hs.EQ53_NUM, hs.EQ53_DEN),
              "hinf_synthesized.yaml": ("hinf_synthesized", "physical_fixed", num, den)}
    for f, d in files.items():
        name, plant, n, dd = expect[f]
        assert set(d) == {"name", "plant", "continuous", "output_limit"}, d.keys()
        assert set(d["continuous"]) == {"num", "den"}
        assert d["name"] == name and d["plant"] == plant
        assert d["output_limit"] == PAR.m_u
        # bit-exact: repr() of every coefficient, read back as floats
        assert all(isinstance(x, float) for x in d["continuous"]["num"] + d["continuous"]["den"])
        assert d["continuous"]["num"] == list(n), (f, d["continuous"]["num"], n)
        assert d["continuous"]["den"] == list(dd), (f, d["continuous"]["den"], dd)
        assert d["continuous"]["den"][0] == 1.0
        lines = texts[f].splitlines()
        assert lines[0].startswith("# H-infinity force controller K_c(s)")
        assert 2 <= sum(1 for x in lines if x.startswith("#")) <= 3
    # Eq. 53 verbatim
    assert files["hinf_paper.yaml"]["continuous"]["num"] == [2.78e9, 2.18e12, 6.95e13, 6.95e10]
    assert files["hinf_paper.yaml"]["continuous"]["den"] == [1.0, 5.52e6, 3.34e11, 1.35e13, 4.3e6]
    # exponent forms without a '.', which PyYAML would read as strings, get one
    for x in (1e-05, 1e16, 3.0e-300, -2e-7, 0.1, 123.0):
        assert yaml.safe_load(hs._yaml_float(x)) == x
    # the committed files are the ones this tool writes (paper: identical text; synthesized:
    # the same controller, see _same_controller)
    for f in files:
        path = os.path.join(REPO, "config", "srpar", f)
        assert os.path.exists(path), path
        committed = yaml.safe_load(open(path, encoding="utf-8"))
        _same_controller(committed["continuous"], files[f]["continuous"], f)
    assert open(os.path.join(REPO, "config", "srpar", "hinf_paper.yaml"), encoding="utf-8").read() \
        == texts["hinf_paper.yaml"]


def test_claim_c_minus_40_45_pole():
    # Eq. 53's denominator has a root at -K_i/K_p with K_i = 1230 A/rad. Tolerance: the
    # first-order worst-case effect of the printed 3-digit rounding of Eq. 53's coefficients
    # (+-0.5 in the third digit) on that root, ~0.21 rad/s (0.5 %).
    c = REP["claim_c"]
    assert abs(c["minus_ki_over_kp"] + 1230.0 / 30.42) < 1e-12
    assert 0.0 < c["rounding_bound"] < 0.5, c["rounding_bound"]
    assert abs(c["root"] - c["minus_ki_over_kp"]) <= c["rounding_bound"], c
    assert abs(c["root"] + 40.45) < 0.005, c["root"]   # "-40.45"
    # ...and Table 1's printed K_i = 1.23 matches no root
    assert not c["printed_ki_holds"]
    # The H-infinity controller's pole at the plant zero -K_i/K_p (mixsyn cancels it) is the
    # mechanism: the synthesized full controllers carry it to solver precision.
    for plant in ("eq48_printed", "physical_fixed"):
        poles = REP["controllers"][f"syn_{plant}"]["full"]["poles"]
        assert min(abs(p - c["minus_ki_over_kp"]) for p in poles if not isinstance(p, list)) < 1e-5


def test_claim_b_and_eq54():
    # Eq. 53 with Eq. 48, ZOH at 1 kHz: unstable (continuous: stable). With physical_fixed: stable.
    l = _loop("hinf_paper", "eq48_printed")
    assert l["continuous"]["stable"] and not l["sampled"]["stable"], l["sampled"]["max_abs_pole"]
    assert _loop("hinf_paper", "physical_fixed")["sampled"]["stable"]
    # Eq. 54 is the 3-digit print of ZOH(Eq. 53) but has lost its DC gain: never used
    assert abs(REP["eq54_num_at_z1"]) < 1e-12
    z = REP["zoh_eq53"]
    assert all(abs(a - b) <= 0.011 for a, b in zip(z["num"], hs.EQ54_NUM))
    assert all(abs(a - b) <= 0.006 for a, b in zip(z["den"], hs.EQ54_DEN))


# ------------------------------------------------------------------------------------------------
# The rig design (README, "The rig design")
# ------------------------------------------------------------------------------------------------

def _rig_loops(name):
    return {(l["mode"], l["delay_samples"]): l for l in RIG["loops"][name]}


def test_rig_plant_from_the_shipped_configuration():
    # D = transport 1 + the drive's 2 (design_rrdmjls_rig.yaml), the same as the RR-DMJLS rig
    # design; K_s / (rho N_p) = 320000 / (2 pi / 0.0025 * 2) = 63.662 N per rad of motor.
    assert RIG_PLANT.delay == 3
    assert abs(RIG_PLANT.force_gain - 320000.0 / (2 * 3.141592653589793 / 0.0025 * 2)) < 1e-9
    # Every mode: an integrator (K_h > 0) and, at high frequency, the locked-load gain K_s/a/s.
    for m in hr.MODES:
        g = hr.plant_rig(RIG_PLANT, m)
        assert sum(1 for p in g.p if p == 0) == 1, m
        w = 1e5
        assert abs(abs(g(1j * w)) * w / RIG_PLANT.force_gain - 1) < 1e-2, m
    # The passive mode's low-frequency gain is K_h / (K_h + K_s J^2) = 20 / 308 of the fixed one's.
    gp, gf = hr.plant_rig(RIG_PLANT, "passive"), hr.plant_rig(RIG_PLANT, "fixed")
    ratio = abs(gp(1e-4j)) / abs(gf(1e-4j))
    assert abs(ratio / (20.0 / (20.0 + 320000.0 * 0.03 ** 2) / (4e5 / (4e5 + 288.0))) - 1) < 1e-3


def test_rig_weights_encode_the_specification():
    we, wu = hr.weight_we_rig(SPEC), hr.weight_wu_rig(SPEC)
    # w_e: 1/eps at DC, 1/M_s at high frequency
    assert abs(abs(we(0.0)) * SPEC.eps_s - 1) < 1e-9
    assert abs(abs(we(1e12j)) * 10 ** (SPEC.m_s_db / 20) - 1) < 1e-6
    # w_u: |K S| <= u_lo below f_r, <= u_hi at high frequency
    assert abs(abs(wu(1e-3j)) * SPEC.u_lo - 1) < 1e-6
    assert abs(abs(wu(1e12j)) * SPEC.u_hi - 1) < 1e-6


def test_rig_controller_is_stable_with_margins_in_every_mode_with_3_and_4_samples():
    # Exact 1 kHz loops (ZOH plant, z^-D, the ZOH controller): D = 3 (1 transport + 2 of the
    # drive) and D = 4 (a second transport sample, the "2 samples of delay"). Margins:
    # the classical minimums for a loop that must survive what its model lacks, GM >= 6 dB and
    # PM >= 30 deg (M_s = 6 dB in w_e guarantees the pair in the design); at least 3 more
    # samples of delay before the phase margin is gone (the rig's whole delay again).
    for name in ("hinf_rig", "hinf_rig_full"):
        for (m, d), l in _rig_loops(name).items():
            assert l["stable"] and l["max_abs_pole"] < 1.0, (name, m, d, l["max_abs_pole"])
            if name == "hinf_rig":
                assert l["gm_db"] >= 6.0, (m, d, l["gm_db"])
                assert l["pm_deg"] >= 30.0, (m, d, l["pm_deg"])
                assert l["delay_margin_samples"] >= 3.0, (m, d, l["delay_margin_samples"])


def test_rig_controller_meets_the_bandwidth_and_rolls_off():
    for (m, d), l in _rig_loops("hinf_rig").items():
        # >= 10 Hz of force bandwidth: |F_s/F_d| stays above -3 dB up to at least 10 Hz (the
        # first crossing, so the soft modes' sag between 5 and 15 Hz counts)
        assert l["bandwidth_hz"] >= 10.0, (m, d, l["bandwidth_hz"])
        # integral action: |S| at the default run's 0.25 Hz reference below 2 %
        assert l["S_at_0_25_hz"] < 0.02, (m, d, l["S_at_0_25_hz"])
        # command noise: the potentiometer's 0.49 N rms gives less than 0.5 rad/s rms of command
        # and less than 0.25 rad/s rms of sample-to-sample change (the design study:
        # 0.1-0.7 rad/s of change)
        assert l["command_noise_per_n"] * SPEC.force_noise < 0.5, (m, d)
        assert l["command_change_noise_per_n"] * SPEC.force_noise < 0.25, (m, d)
    k = RIG["_zpk"]["reduced"]
    kd = hs.c2d_zoh(k.ss(), RIG_PLANT.t_s)

    def mag(f):
        return abs(hs.ss_response(kd, [complex(np.exp(2j * np.pi * f * RIG_PLANT.t_s))])[0])
    # the roll-off: |K| falls above f_r = 50 Hz, and at Nyquist it is below 0.15 (rad/s)/N
    assert mag(100.0) < mag(50.0) and mag(200.0) < 0.5 * mag(50.0)
    assert mag(500.0) < 0.15


def test_rig_shipped_filter_is_the_design():
    # hinf_rig.yaml is what the tool writes (the same controller, see _same_controller), and
    # hinf_rig_1khz.yaml, the discrete filter the runtime loads, is the ZOH of
    # it: the same frequency response (seactl reports 1.3e-5 against the partial-fraction
    # ZOH) and a stable loop with it in every mode, 3 and 4 samples of delay.
    num, den = hr.rig_polynomials(RIG)
    committed = yaml.safe_load(open(os.path.join(REPO, "config", "srpar", "hinf_rig.yaml"),
                                    encoding="utf-8"))
    assert committed["name"] == "hinf_rig"
    _same_controller(committed["continuous"], {"num": list(num), "den": list(den)}, "hinf_rig.yaml")
    f = yaml.safe_load(open(os.path.join(REPO, "config", "srpar", "hinf_rig_1khz.yaml"),
                            encoding="utf-8"))
    assert f["source"] == "hinf_rig.yaml" and f["sample_time"] == RIG_PLANT.t_s
    kd = (np.array(f["a"], float), np.array(f["b"], float)[:, None],
          np.array(f["c"], float)[None, :], np.array([[f["d"]]], float))
    kref = hs.c2d_zoh(RIG["_zpk"]["reduced"].ss(), RIG_PLANT.t_s)
    # Against this machine's synthesis, so to the 1e-3 of _same_controller over its band (the
    # C++ test ShippedFiles.DiscreteFiltersAreTheZohOfTheirContinuousControllers checks the ZOH
    # of the committed continuous file itself to 1e-4).
    zz = np.exp(1j * np.logspace(-1, np.log10(np.pi / RIG_PLANT.t_s), 400) * RIG_PLANT.t_s)
    rel = np.abs(hs.ss_response(kd, zz) / hs.ss_response(kref, zz) - 1)
    assert float(np.max(rel)) < 1e-3, float(np.max(rel))
    for m in hr.MODES:
        for d in (RIG_PLANT.delay, RIG_PLANT.delay + 1):
            poles = hs.closed_loop_poles(hr.sampled_plant(RIG_PLANT, m, d), kd)
            assert float(np.max(np.abs(poles))) < 1.0, (m, d)


def test_rig_paper_eq53_is_unstable_on_the_rig_plant():
    # The paper's Eq. 53 with the rig's delay: unstable in every mode (its ~400 rad/s crossover
    # loses ~80 deg to 3.5 ms), which the simulation shows as a limit cycle at the current limit
    # (test/experiments/hinf_rig_test.cpp). The earlier synthesized filter (hinf_synthesized)
    # is stable but slow on the soft modes: its passive force bandwidth is below 1 Hz.
    for (m, d), l in _rig_loops("hinf_paper").items():
        assert not l["stable"] and l["max_abs_pole"] > 1.01, (m, d, l["max_abs_pole"])
    for (m, d), l in _rig_loops("hinf_synthesized").items():
        assert l["stable"], (m, d)
        if m == "passive":
            assert l["bandwidth_hz"] < 1.0, (d, l["bandwidth_hz"])


def main() -> int:
    tests = [(n, f) for n, f in sorted(globals().items()) if n.startswith("test_") and callable(f)]
    failed = 0
    for name, fn in tests:
        try:
            fn()
            print(f"PASS {name}")
        except Exception:  # noqa: BLE001 - report every failure, then exit non-zero
            failed += 1
            print(f"FAIL {name}")
            traceback.print_exc()
    print(f"{len(tests) - failed}/{len(tests)} passed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
