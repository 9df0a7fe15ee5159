# A second subject with other ankle impedances than Table 1's (a stiffer resistive ankle, a
# more limp passive one, heavier pushes), to check that the impedance detector needs no
# retuning: its bounds come from these numbers. Markov chain and the paper detector's
# thresholds as for the Table 1 subject (its prescription: prescriptions/second_subject.yaml).
# Modes are numbered as in Table 1: 1 fixed, 2 resistive, 3 passive.
name: second_subject

modes:
  fixed:        # mid-stance; chosen so that Z_l -> infinity (platform effectively fixed)
    inertia: 50.0        # J_h [kg m^2]
    damping: 1.0e5       # C_h [N m s/rad]
    stiffness: 4.0e5     # K_h [N m/rad]
  resistive:
    inertia: 0.06
    damping: 8.0
    stiffness: 350.0
  passive:
    inertia: 0.015
    damping: 0.3
    stiffness: 12.0

lower_limits:   # Table 1, last column
  inertia: 0.0001
  damping: 0.001
  stiffness: 0.0

# P of Eq. 36: rows = from (fixed, resistive, passive), columns = to; applied once per T_s.
transition_matrix:
  - [0.95, 0.05, 0.0]
  - [0.0,  0.9,  0.1]
  - [0.0,  0.1,  0.9]

# How fast this person changes their own ankle torque tau_h, per mode in which the ankle moves
# [N m/s]: the impedance estimator's bound on tau_h' (how far a push can move K_h-hat). A
# property of the person (a clinician's estimate, or measured); the simulated patient
# (simulated/second_subject.yaml) pushes no faster.
push_rate:
  resistive: 1.0053096492  # the simulated push's fastest: 2.0 N m x 2 pi x 0.08 Hz
  passive: 0.0              # limp: no push of their own

mode_detector:  # Eqs. 37-38 with Table 1 numbering
  cutoff_frequency: 0.1        # f_c [Hz] of the |w_l| low-pass
  fixed_max_velocity: 1.0      # [rad/s]
  resistive_max_velocity: 2.0  # [rad/s]
  angle_threshold: 0.1         # [rad]
  dwell_time: 0.05             # [s], against chatter (not in the paper)
