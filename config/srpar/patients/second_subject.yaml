# A second subject with other ankle impedances than Table 1's (a stiffer resistive ankle, a
# more limp passive one, heavier pushes), to check that the impedance detector needs no
# retuning: its bounds come from these numbers. Markov chain, impedance law and the paper
# detector's thresholds as for the Table 1 subject.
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

# The simulated patient's own torque tau_h per mode [N m], timed from the mode's entry (not in
# the paper; Sec. 5.2 asks for its estimate). Each: zero | constant (value) | sine (amplitude,
# frequency <= 3 Hz, offset, phase) | steps (times, values); |tau_h| <= 150 N m.
voluntary_torque:
  activation_time_constant: 0.05   # [s] muscles take 10-100 ms to (de)activate: no steps
  fixed:        # mid-stance, foot loaded: part of the body weight on the plate, ankle locked
    type: constant
    value: 5.0
  resistive:
    type: sine
    amplitude: 2.0
    frequency: 0.08
  passive:      # limp: the platform leads
    type: zero

impedance:      # Eq. 22, Table 3's first test
  stiffness: 15.0       # K_v [N m/rad]
  damping: 0.0          # B_v [N m s/rad]

mode_detector:  # Eqs. 37-38 with Table 1 numbering
  cutoff_frequency: 0.1        # f_c [Hz] of the |w_l| low-pass
  fixed_max_velocity: 1.0      # [rad/s]
  resistive_max_velocity: 2.0  # [rad/s]
  angle_threshold: 0.1         # [rad]
  dwell_time: 0.05             # [s], against chatter (not in the paper)
