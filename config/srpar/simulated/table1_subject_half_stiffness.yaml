# A simulated person whose ankle is half as stiff as Table 1's subject in the resistive and the
# passive mode (100 and 10 N m/rad; the fixed mode, the platform locked, as Table 1's), all else
# as patients/table1_subject.yaml. For sim.patient: the plant of a patient that the run's patient
# file, and so its design, has not seen (docs/identification.md).
# Modes are numbered as in Table 1: 1 fixed, 2 resistive, 3 passive.
name: table1_subject_half_stiffness

modes:
  fixed:        # mid-stance; chosen so that Z_l -> infinity (platform effectively fixed)
    inertia: 50.0        # J_h [kg m^2]
    damping: 1.0e5       # C_h [N m s/rad]
    stiffness: 4.0e5     # K_h [N m/rad]
  resistive:    # the user holds the platform near neutral (stance, Lee et al. 2016)
    inertia: 0.08
    damping: 5.0
    stiffness: 100.0
  passive:      # the user lets the platform lead (swing)
    inertia: 0.02
    damping: 0.5
    stiffness: 10.0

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
# (simulated/table1_subject.yaml) pushes no faster.
push_rate:
  resistive: 0.3141592654   # the simulated push's fastest: 1.0 N m x 2 pi x 0.05 Hz
  passive: 0.0              # limp: no push of their own

mode_detector:  # Eqs. 37-38 with Table 1 numbering
  cutoff_frequency: 0.1        # f_c [Hz] of the |w_l| low-pass
  fixed_max_velocity: 1.0      # [rad/s]
  resistive_max_velocity: 2.0  # [rad/s]
  angle_threshold: 0.1         # [rad]
  dwell_time: 0.05             # [s], against chatter (not in the paper)
