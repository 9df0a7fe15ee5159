# The paper's SRPAR design, reproduced as published: RR-DMJLS with Table 2's gains under the
# impedance law (Eq. 22) following a sinusoidal ankle trajectory, the simulated user resistive for
# 5 s, then passive (Sec. 4.2), the mode detector (Eqs. 37-38) choosing the gain row; the
# idealized drive of Table 1 (velocity PI, Eq. 3) and no CANopen delay, as the paper assumed.
# The closed-loop tests that check our reading of the paper run this preset.
rig: srpar
platform: platform.yaml
patient: patients/table1_subject.yaml
prescription: prescriptions/table1_subject.yaml   # the therapist's limits, impedance and wall

loop:
  rate: 1000.0        # [Hz]; must be 1 / platform.sample_time
  duration: 10.0      # [s]
  clock: realtime       # realtime: absolute CLOCK_MONOTONIC deadlines; simulated: as fast as the CPU allows
  realtime:
    priority: 80        # SCHED_FIFO; without the privilege seactl says so once and runs anyway
    cpu: -1             # pin the loop thread to this CPU (-1: no pinning)
    lock_memory: true   # mlockall + a prefaulted stack
    required: false     # true: refuse to run without SCHED_FIFO and mlockall
  overrun:
    policy: catch_up    # catch_up | skip | fault
    fault_after: 5      # consecutive overruns that fault (policy: fault)

supervisor:             # limits come from the URDF (angle, effort) and the platform (speed)
  stale_cycles: 2       # a sensor that has not advanced for more cycles than this is stale
  stop_timeout: 0.5     # [s] the quick stop may take this long before the drive is disabled
  standstill_velocity: 1.0   # [rad/s] below this the quick stop is complete
  watchdogs:
    # The paper's idealized drive (Table 1's velocity PI, no winding, no I2t) with the paper's
    # design: its motor current sits at the limit about half the time (README, "SRPAR force
    # control"), which would stop any motor's run. Here the trips are only reported, so that the
    # paper's figures can be reproduced; check-config refuses 'report' on any other drive.
    action: report

telemetry:               # on a rig: url "udpm://239.255.76.67:7667?ttl=0" (the LCM default)
  enabled: true
  url: "file://../../build/seactl_run_paper.lcmlog?mode=w"   # this run's log; decode: tools/telemetry/decode_log.py
  channel_prefix: SEACTL_
  accept_commands: false  # a rehabilitation robot must not move because of a network message

backend: sim

sim:
  seed: 1
  drive_model: paper # paper: Table 1's velocity PI (Eq. 3); rig: a real EPOS (current and velocity loops)
  command_delay: 0    # samples from write to the drive applying it (1 on CANopen)
  substeps: 10        # integration sub-steps per sample (saturation resolved to 100 us)
  mode_switching:
    type: schedule
    times: [0.0, 5.0]
    modes: [resistive, passive]
  patient_torque:
    type: zero
  simulated_patient: simulated/table1_subject.yaml   # what the simulated person does of their own accord
  sensors:
    quantize: true
    potentiometer_noise: 0.0005   # [V] rms at the ADC input
    measurement_delay: 0          # samples (0 or 1)

controller:
  type: rrdmjls
  estimator:
    velocity_cutoff: 40.0   # [Hz] rate filter of the estimator
  output_limit: 523.6       # M_u [rad/s], Eq. 52
  rrdmjls:
    design: design_rrdmjls.yaml
    gains: gains_rrdmjls.yaml
  mode:
    source: detector
    initial: resistive
  reference:
    type: impedance
    trajectory:             # desired ankle angle [rad]
      type: sine
      amplitude: 0.2
      frequency: 0.25
