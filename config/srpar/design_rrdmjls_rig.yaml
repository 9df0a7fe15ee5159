# RR-DMJLS design for the rig (issue: force control that a real motor can run). The model of
# SrparRigRegulatorModel: the velocity-source physics of Eq. 20, the command delay of the CANopen
# path and the drive, the velocity-source feedforward; uncertainty rows from the parameter ranges
# below (not Eq. 34's printed rows); and a steady-state Kalman filter on the potentiometer and
# the encoder, designed on the same model (the measurement path).
#   seactl design rrdmjls --config config/srpar/design_rrdmjls_rig.yaml --out config/srpar/gains_rrdmjls_rig.yaml
plant: srpar_rig
platform: platform.yaml
patient: patients/table1_subject.yaml

delay:
  transport: 1   # samples: the EPOS applies an RPDO's command at the next SYNC
  # samples: the equivalent delay of the drive's velocity loop. Identified on the rig-like drive
  # (sim.drive_model: rig) with a 0.5-150 Hz open-loop chirp of the motor velocity command:
  # w_m/u has |.| within 0.95-1.03 up to 60 Hz and a phase of -11.6 deg at 10 Hz and -45.5 deg at
  # 40 Hz, i.e. 3.2 ms of delay, of which 1 ms is the transport: 2 samples.
  drive: 2

# With `design rrdmjls --identified`: the drive the delay above stands for, as `seactl identify`
# measured it on the modelled EPOS (tools/identify/commissioning_goals.sh, the shipped case:
# 115.5 Hz, zeta 0.70, -3 dB at 117 Hz). A rig whose drive lags more than this one (2 zeta / w_n
# longer by more than half a sample) gets its command through a prefilter that makes its drive
# answer as this one (DriveLagCompensator, in the gain table), and the design is made for this
# one: designed for the slow lag itself the regulator backs its feedback off. The velocity loop
# x 0.3 (21 Hz): 2.094 N tracking designed for its lag, 1.003 N compensated (verify PASS, 0.51 dB;
# docs/identification.md, "A slow drive compensated to the modelled one").
# A drive as fast or faster is designed for as measured.
drive_compensation:
  target: {natural_frequency: 115.5, damping: 0.70}

parameter_ranges:        # relative half-ranges the gains must hold for
  spring_stiffness: 0.1  # K_s: spring tolerance and preload
  load_inertia: 0.5      # J_l: the patient's foot and shoe differ from Table 1's
  load_damping: 0.5      # C_l
  drive_gain: 0.1        # the drive's velocity-loop gain (encoder velocity, filter)

# Q = diag(load_rate, force_error, integral, 0 ...), R = command. The rule, against the
# specification (force bandwidth >= 10 Hz, a command that does not buzz): q_int / q_F = 1000 s^-2
# puts the integral's zero near 5 Hz, below the crossover; then the largest common scale of
# q_F and q_int whose predicted closed loop (`seactl design rrdmjls --sweep`: the plant with the
# patient's stiffness, the 3-sample delay, this Kalman filter and the sensor noise) keeps the
# peak of F_s/F_d at most +3.5 dB (|T| <= 1.5, the usual robustness bound on the complementary
# sensitivity) and the command's sample-to-sample change below 1 rad/s rms in every mode. The
# sweep gives +3.06 dB / 0.47 rad/s at scale 1 and +3.82 dB / 0.58 rad/s at scale 3: scale 1.
# (With a filter per mode the peaks were 1 dB lower; the common filter below costs that.) The
# -3 dB bandwidth is beyond 40 Hz at every scale (the velocity-source feedforward); the feedback
# sets the accuracy below it (10 % tracking error at 4.6 / 4.7 / 1.3 Hz in fixed / resistive /
# passive, the passive dip being the ankle's own antiresonance near 5 Hz).
weights:
  load_rate: 0.0
  force_error: 1.0
  integral: 1000.0
  command: 1.0

estimator:
  # The filter's load model: the resistive mode's for every gain row (not each row's own). The
  # detector's decision lags a switch by up to ~150 ms (into resistive, where the ankle barely
  # moves); a filter that switches with it runs that long on a load model 600x off (fixed:
  # J_l = 50 kg m^2), and over 20 seeds of Markov switching that made the force tracking
  # +49 % worse on average (+202 % worst) than the same runs given the true mode. One model for
  # all: +0.9 % (+2.8 % worst), for 1.19 N instead of 1.07 N in the default run. The encoder
  # carries the force either way; the mode then only changes the gain row. (The passive load,
  # J_l 0.021 and C_l 4.0 against 0.081 and 8.5, in the passive and resistive rows tracked
  # better at the switch only because the same disturbance rate moves a lighter load faster:
  # with the rate scaled by J_l^2 to the same filter speed it tracked as this one, 1.17 N.)
  model: resistive
  force_noise: 0.49        # [N rms] potentiometer: 0.4 N of ADC noise and a ~1 N quantum
  encoder_noise: 0.00091   # [rad rms] one count of 2000 per revolution / sqrt(12)
  # [N m rms per sample] how fast tau_h + K_h phi_l may change: 50 N m/s rms. A switch from
  # resistive to passive drops K_h by 180 N m/rad in the simulated person's one sample; the
  # filter learns it at this rate, the faster the louder. Measured (the default run; issue 21's
  # slowest plants redesigned from their identification; 100 N blended passive steps):
  #   rate  tracking  +2 samples  drive x0.3  command change  above 50 Hz  steps' change
  #   0.03  1.177 N   1.557 N     2.171 N     0.900 rad/s     0.34 %       0.61 rad/s
  #   0.05  1.075     1.459       2.094       0.906           0.45         0.78
  #   0.10  0.997     1.380       2.016       1.029           0.81         1.15
  # 0.05 meets the 1.5 N goal on a drive two samples later at 1 % more command change. (With
  # the oscillation watchdog's floor over the share's window alone, a sharp step from rest in
  # passive mode tripped it from 0.04 up: loop_watchdogs.h.)
  disturbance_step: 0.05
  velocity_noise: 1.0      # [rad/s rms] the drive's velocity error against its set-point

mu: 1.0e6
lambda: 1.0e14
terminal_p: 1.0e3
tolerance: 1.0e-12
max_iterations: 200000
