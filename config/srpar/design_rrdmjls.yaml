# RR-DMJLS design inputs for the SRPAR: Sec. 3.1.4 and Eqs. 33-36 of Jutinico et al. 2017, as
# corrected as the README says (errata). `seactl design rrdmjls --config config/srpar/design_rrdmjls.yaml
# --out config/srpar/gains_rrdmjls.yaml` turns it into the gain table the runtime loads.
plant: srpar
platform: platform.yaml
patient: patients/table1_subject.yaml   # per-mode ankle (Table 1) and P of Eq. 36

design_model:
  reading: velocity_source          # Eq. 20 from the physics; paper_eq27 reproduces Eq. 27
  discretization: exact_zoh_joint   # plant and integral state together (Eq. 27's B(5) = -2e-6)

mu: 9.998e6          # Sec. 3.1.4
lambda: 1.0e17       # Sec. 3.1.4; must exceed ||mu H^T H|| = 1.41e13 (Eq. 44)
terminal_p: 1.0e10   # P_i(N) = 1e10 I_5
tolerance: 1.0e-12   # relative change of P at which the backward recursion has converged
max_iterations: 100000

weights:
  q: [1, 1, 1, 1, 1]   # Q_i = I_5
  r: 1.0               # R_i = 1

# H of Eq. 33 (the same for all modes) padded with 0 for the integral state. E_F and E_B of
# Eq. 34 over the states [dF_s, F_s, phi_m, phi_l, x_int]. Eq. 34 lost digits: mode 1's row has
# four entries (phi_l's 0 restored), and mode 3's second entry is -793.7, not -79.4, as
# E_F + E_B K = 0 (Eq. 45) with Table 2's K_3 requires (47.46 * 16.724 = 793.7).
uncertainty:
  fixed:
    h: [-1187, -10.3, -0.5, 10, 0]
    e_f: [[-0.86, -330.0, 0, 0, 1308]]
    e_b: [[-118.00]]
  resistive:
    h: [-1187, -10.3, -0.5, 10, 0]
    e_f: [[-0.43, -661.0, 0, 72, 4448]]
    e_b: [[-59.30]]
  passive:
    h: [-1187, -10.3, -0.5, 10, 0]
    e_f: [[-0.31, -793.7, 0, 72, 3768]]
    e_b: [[-47.46]]
