# The subject of Jutinico et al. 2017: human parameters of Table 1 per operation mode, the
# Markov chain of Eq. 36 and the mode detector of Eqs. 37-38 (the patient model; the impedance
# law's K_v, B_v of Sec. 4.2 are a therapist's: prescriptions/table1_subject.yaml).
# Modes are numbered as in Table 1: 1 fixed, 2 resistive, 3 passive.
name: table1_subject

modes:
  fixed:        # mid-stance; chosen so that Z_l -> infinity (platform effectively fixed)
    inertia: 50.0        # J_h [kg m^2]
    damping: 1.0e5       # C_h [N m s/rad]
    stiffness: 4.0e5     # K_h [N m/rad]
  resistive:    # the user holds the platform near neutral (stance, Lee et al. 2016)
    inertia: 0.08
    damping: 5.0
    stiffness: 200.0
  passive:      # the user lets the platform lead (swing)
    inertia: 0.02
    damping: 0.5
    stiffness: 20.0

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
