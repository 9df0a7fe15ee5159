# The FourByThree joint 1 on its rig: the EPOS4 in CST on can0 (README, rig-PC guide; first
# power-on checklist first). The PD-PI cascade (run_default.yaml) on the trapezoid of Sec. 4; the
# prescription announces the 2 kg disk at 3 s: mount it then, or name a prescription without it.
rig: fourbythree_joint
joint: joint1.yaml
prescription: prescriptions/sec4_disk_change.yaml   # the task: its payloads and limits
loop:
  rate: 1000.0
  duration: 7.0
  clock: realtime        # realtime: absolute CLOCK_MONOTONIC deadlines; simulated: as fast as the CPU allows
  realtime:
    priority: 80        # SCHED_FIFO; without the privilege seactl says so once and runs anyway
    cpu: -1             # pin the loop thread to this CPU (-1: no pinning)
    lock_memory: true   # mlockall + a prefaulted stack
    required: true      # on the rig: refuse to run without SCHED_FIFO and mlockall
  overrun:
    policy: catch_up    # catch_up | skip | fault
    fault_after: 5      # consecutive overruns that fault (policy: fault)
supervisor:             # limits come from the URDF (angle, velocity, effort) and the joint (torque)
  stale_cycles: 2       # a sensor that has not advanced for more cycles than this is stale
  stop_timeout: 0.5     # [s] the quick stop may take this long before the drive is disabled
  standstill_velocity: 1.0   # [rad/s] below this the quick stop is complete
  braking_stop:         # the cascade's controlled stop (docs/safety.md): brake to rest, then torque off
    deceleration: 4.0   # [rad/s^2] the brake's peak (half cosine): 0.332 rad from the prescribed 1.3 rad/s
    timeout: 2.0        # [s] not at rest by then: the quick stop
    rest_velocity: 0.05 # [rad/s] link speed at rest

telemetry:               # on a rig: url "udpm://239.255.76.67:7667?ttl=0" (the LCM default)
  enabled: true
  url: "udpm://239.255.76.67:7667?ttl=0"   # decode: tools/telemetry/decode_log.py
  channel_prefix: SEACTL_
  accept_commands: false  # a rehabilitation robot must not move because of a network message

# The rig's backend: a maxon EPOS4 in Cyclic Synchronous Torque (mode 10) over CANopen (README,
# "EPOS backend" and the rig-PC guide); torques per mille of the motor's rated torque from
# joint1.yaml's drive section. The `sim:` section below is not used by the rig (only by a
# virtual drive given this file).
backend: epos
epos:
  bus: socketcan:can0         # ip link set can0 up type can bitrate 1000000
  node_id: 1                   # the drive's CANopen node-ID (EPOS DIP switches / Studio)
  master_node_id: 127          # this controller's heartbeat producer ID
  emergency_stop_input:        # the operator's emergency stop, wired normally closed to a
    bit: 16                    # drive input: its bit of 0x60FD, 1 while released (docs/safety.md)
  device: epos4                # CST (mode 10) is an EPOS4 mode
  velocity_notation: -1        # EPOS4 0x60A9: 0x606C in 10^-1 rpm (inside maxon's ranges)
  sdo_timeout_ms: 50
  sdo_retries: 2
  boot_timeout_ms: 2000        # wait for the boot-up message after NMT reset communication
  boot_attempts: 3
  heartbeat_producer_ms: 10    # ours; the drive consumes it:
  drive_heartbeat_consumer_ms: 50  # 0x1016:01; on loss 0x6007 = 3: the drive quick-stops (torque to zero)
  drive_heartbeat_ms: 10       # 0x1017
  heartbeat_timeout_ms: 50     # our consumer of the drive's heartbeat
  sync_window_us: 800          # TPDOs after this from their SYNC are late (0x1007)
  lockstep_window_ms: 200      # simulated clock only: the lock-step wait for the TPDOs
sim:
  seed: 1
  command_delay: 0    # the CANopen path itself delays the command by one SYNC (the drive uses 0)
  substeps: 10
  external_torque:
    type: zero
  coulomb_friction: true
  backlash: true
  sensors:
    quantize: true
    measurement_delay: 0   # the virtual drive samples at each SYNC (it uses 0)
controller:
  type: cascade
  estimator:
    velocity_cutoff: 40.0    # [Hz] motor- and link-velocity filter (README, rotary joint)
  cascade:
    velocity_crossover: 3    # w_dv-hat of Tables 1-8: 3 w_n = 86.57 rad/s (Sec. 4)
    gains: scheduled         # scheduled: rules re-evaluated at each payload change | frozen
    bumpless_time_constant: 0.05   # [s] decay of the outer loop's transfer offset
    trajectory:              # Sec. 4's trapezoids; the paper does not print their timing
      type: trapezoid
      waypoints: [0.0, 1.5708, 0.0]   # [rad], within the URDF limits
      max_velocity: 1.0      # [rad/s], at most the URDF velocity limit
      max_acceleration: 2.0  # [rad/s^2]
      start: 0.5             # [s] at rest before the first move
      dwell: 1.0             # [s] at rest at each waypoint
    inertia_estimate:        # beyond the paper: RLS on the link's dynamics (README, rotary joint)
      enabled: false         # true: once confident, the gains follow the estimated J_l
      filter_cutoff: 5.0     # [Hz] state-variable filter of q and the spring torque
      memory: 0.5            # [s] forgetting
      confident_residual: 0.05   # RMS residual / RMS spring torque below this ...
      check_window: 0.1      # [s] ... over this window ...
      min_acceleration: 0.5  # [rad/s^2] ... while the link is accelerated this much (RMS)
      min_change: 0.05       # relative change of J_l-hat that starts a re-schedule
      rate: 1.0              # [kg m^2/s] fastest change of the gains' J_l
