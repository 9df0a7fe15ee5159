# The FourByThree joint 1 with the 0.5 kg disk, simulated with Coulomb friction and backlash,
# driven open loop by a motor-torque sinusoid (the closed loop is run_default.yaml).
rig: fourbythree_joint
joint: joint1.yaml
prescription: prescriptions/disk_0.5kg.yaml   # the task: its payloads and limits
loop:
  rate: 1000.0
  duration: 5.0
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
  seed: 1
  command_delay: 0    # samples from write to the drive applying it (1 on CANopen)
  substeps: 10
  external_torque:
    type: zero
  coulomb_friction: true
  backlash: true
  sensors:
    quantize: true
    measurement_delay: 0
controller:
  type: open_loop
  estimator:
    velocity_cutoff: 40.0   # [Hz] rate filter of the estimator
  command:              # motor torque [N m]
    type: sine
    amplitude: 8.0
    frequency: 0.5
