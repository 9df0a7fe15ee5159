# The default SRPAR run: RR-DMJLS force control of the rig design (design_rrdmjls_rig.yaml: the
# command delay, the Kalman filter on the potentiometer and the encoder, the velocity-source
# feedforward, anti-windup on the drive's current) under the impedance law (Eq. 22) following a
# sinusoidal ankle trajectory; the simulated user resistive for 5 s, then passive (Sec. 4.2),
# the impedance mode detector (the ankle's stiffness estimated online) choosing the gain row, the
# patient pushing with the voluntary torque of its file; the drive as the rig has it (an EPOS with
# its current and velocity loops) and the CANopen path's one sample of delay.
# The paper's own design is run_paper.yaml.
rig: srpar
platform: platform.yaml
patient: patients/table1_subject.yaml
prescription: prescriptions/table1_subject.yaml   # the therapist's limits, impedance and wall

loop:
  rate: 1000.0        # [Hz]; must be 1 / platform.sample_time
  duration: 10.0      # [s]
  clock: realtime      # realtime: absolute CLOCK_MONOTONIC deadlines; simulated: as fast as the CPU allows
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

telemetry:               # on a rig: url "udpm://239.255.76.67:7667?ttl=0" (the LCM default)
  enabled: true
  url: "file://../../build/seactl_run.lcmlog?mode=w"   # this run's log; decode: tools/telemetry/decode_log.py
  channel_prefix: SEACTL_
  accept_commands: false  # a rehabilitation robot must not move because of a network message

backend: sim

sim:
  seed: 1
  drive_model: rig   # rig: a real EPOS (current and velocity loops); paper: Table 1's velocity PI (Eq. 3)
  command_delay: 1    # samples from write to the drive applying it (1 on CANopen; 0 is the paper's idealization)
  substeps: 10        # integration sub-steps per sample (saturation resolved to 100 us)
  mode_switching:
    type: schedule
    times: [0.0, 5.0]
    modes: [resistive, passive]
  patient_torque:
    type: zero
  voluntary_torque: patient   # patient: the simulated patient's own torque per mode; none (paper)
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
    design: design_rrdmjls_rig.yaml
    gains: gains_rrdmjls_rig.yaml
  mode:
    source: detector
    detector: impedance     # impedance: from the ankle's estimated stiffness; paper: Eqs. 37-38
    initial: resistive
  reference:
    type: impedance
    trajectory:             # desired ankle angle [rad]
      type: sine
      amplitude: 0.2
      frequency: 0.25
