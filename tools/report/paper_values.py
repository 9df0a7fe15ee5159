"""The published numbers the report compares against, as printed (hardware measurements of the
papers), with where each comes from. Only the papers' values live here; ours come from the runs.
"""

# Jutinico et al. 2017 (SRPAR), Sec. 4.1: e_qc of Eq. 55 [%], force steps 100/0/-100 N in 8 s.
# Fig. 6 (RR-DMJLS): A fixed, B resistive, C resistive and passive (the Markov chain moving
# between modes 2 and 3). Fig. 8 (H-infinity): fixed, resistive, passive.
EQC_RRDMJLS = {"fixed": 14.24, "resistive": 11.97, "resistive-passive": 11.9}
EQC_HINF = {"fixed": 5.89, "resistive": 8.23, "passive": 23.29}

# Sec. 4.1, Fig. 9: closed-loop F_s/F_d to a 100 N 0-8 Hz chirp, passive and resistive.
# (peak |G| [dB], -3 dB bandwidth [Hz], phase at cut-off [deg])
CHIRP = {
    "hinf": {"passive": (-1.6, 0.2, -43.0), "resistive": (0.86, 1.39, -79.0)},
    "rrdmjls": {"passive": (0.9, 1.2, -110.0), "resistive": (0.32, 1.5, -75.0)},
}

# Table 3 (K_v = 15 N m/rad): K_r [N m/rad] and e_Kv [%] per mode; with B_v = 5 also B_r
# [N m s/rad] and e_Bv [%]. The extracted table is scrambled in its B_v = 5 block; the columns
# are fixed by the arithmetic e = |v - r| / v: K_r 15.38 -> 2.53 %, 15.91 -> 6.07 % (printed
# 6.06); B_r 4.86 -> 2.80 %, 4.70 -> 6.00 %. The conclusions (Sec. 5.1: 97.47 / 97.2 % resistive,
# 93.94 / 94 % passive for stiffness / damping) agree with that reading.
TABLE3 = {
    ("hinf", 0): {"resistive": {"kr": 16.44, "e_kv": 9.60}, "passive": {"kr": 7.00, "e_kv": 53.33}},
    ("rrdmjls", 0): {"resistive": {"kr": 15.28, "e_kv": 1.86},
                     "passive": {"kr": 16.13, "e_kv": 7.53}},
    ("rrdmjls", 5): {"resistive": {"kr": 15.38, "e_kv": 2.53, "br": 4.86, "e_bv": 2.80},
                     "passive": {"kr": 15.91, "e_kv": 6.06, "br": 4.70, "e_bv": 6.00}},
}

# Ghidini et al., Sec. 3.3: Ms over the box "much smaller than 1.4" (inner, Fig. 6) and
# "limited to 1.4" (outer, Fig. 7), both for w_dv-hat = 10 (w_dp-hat = 1).
MS_LIMIT = 1.4
