# SRPAR with the patient jumping between resistive and passive by a Markov chain, a patient
# torque, one sample of sensor delay: a harder open-loop scenario for the simulated plant.
rig: srpar
platform: platform.yaml
patient: patients/table1_subject.yaml
prescription: prescriptions/table1_subject.yaml   # the therapist's limits, impedance and wall
loop:
  rate: 1000.0
  duration: 10.0
  clock: simulated       # realtime: absolute CLOCK_MONOTONIC deadlines; simulated: as fast as the CPU allows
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

telemetry:
  enabled: false
  url: "udpm://239.255.76.67:7667?ttl=0"
  channel_prefix: SEACTL_
  accept_commands: false  # a rehabilitation robot must not move because of a network message

backend: sim
sim:
  seed: 7
  drive_model: paper # paper: Table 1's velocity PI (Eq. 3); rig: a real EPOS (current and velocity loops)
  command_delay: 0    # samples from write to the drive applying it (1 on CANopen)
  substeps: 10
  mode_switching:
    type: markov
    initial_mode: resistive
    period: 0.5       # [s]: one transition of Eq. 36 every 0.5 s
  patient_torque:
    type: sine
    amplitude: 2.0    # [N m]
    frequency: 0.3
  simulated_patient: simulated/table1_subject.yaml   # what the simulated person does of their own accord
  sensors:
    quantize: true
    potentiometer_noise: 0.0005
    measurement_delay: 1
controller:
  type: open_loop
  estimator:
    velocity_cutoff: 40.0   # [Hz] rate filter of the estimator
  command:
    type: sine
    amplitude: 40.0
    frequency: 0.5
