# The paper's SRPAR run (run_paper.yaml) on the EPOS backend against the virtual EPOS (seactl canhub +
# seactl virtual-epos, README "EPOS backend"): RR-DMJLS force control under the impedance law (Eq. 22) following a
# sinusoidal ankle trajectory; the simulated user resistive for 5 s, then passive (Sec. 4.2),
# the mode detector (Eqs. 37-38) choosing the gain row.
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
  # A sensor that has not advanced for more cycles than this is stale. 20 here, against 2 in
  # run_epos_rig.yaml: this file runs the virtual drive on the same machine as seactl, and on a
  # shared machine without PREEMPT_RT the host stalls even a SCHED_FIFO 80 thread for up to
  # ~6 ms now and then (measured under the test suite: master wake-ups up to 5.7 ms late, runs
  # of 4-8 cycles without a fresh TPDO): with 2 such a stall ends 9 runs of 10 in a staleness
  # stop that says nothing about the loop. The summary's "longest sensor wait" shows the margin.
  # A rig PC runs PREEMPT_RT and keeps 2.
  stale_cycles: 20
  stop_timeout: 0.5     # [s] the quick stop may take this long before the drive is disabled
  standstill_velocity: 1.0   # [rad/s] below this the quick stop is complete
  watchdogs:
    # The virtual drive simulates the paper's idealized drive (sim.drive_model: paper) under the
    # paper's design, whose current sits at its limit about half the time: the trips are only
    # reported. The master refuses 'report' on any drive but seactl's virtual one.
    action: report

telemetry:               # on a rig: url "udpm://239.255.76.67:7667?ttl=0" (the LCM default)
  enabled: true
  url: "file://../../build/seactl_run_epos.lcmlog?mode=w"   # this run's log; decode: tools/telemetry/decode_log.py
  channel_prefix: SEACTL_
  accept_commands: false  # a rehabilitation robot must not move because of a network message

# The rig's backend: a maxon EPOS over CANopen (README, "EPOS backend" and the rig-PC guide).
# Here the bus is a `seactl canhub` socket and the drive `seactl virtual-epos`, which runs the
# `sim:` section's plant below; on the rig, see run_epos_rig.yaml.
backend: epos
epos:
  bus: unix:/tmp/seactl_can0.sock   # unix:PATH (seactl canhub PATH) or socketcan:IFACE
  node_id: 1                   # the drive's CANopen node-ID (EPOS DIP switches / Studio)
  master_node_id: 127          # this controller's heartbeat producer ID
  emergency_stop_input:        # the operator's emergency stop, wired normally closed to a
    bit: 16                    # drive input: its bit of 0x60FD, 1 while released (docs/safety.md)
  device: epos4                # epos4: CSV (mode 9), 0x3160:01; epos2: PVM (mode 3), 0x207C:01
  velocity_notation: -1        # EPOS4 0x60A9: 0x60FF/0x606C in 10^-1 rpm (inside maxon's ranges)
  sdo_timeout_ms: 50
  sdo_retries: 2
  boot_timeout_ms: 2000        # wait for the boot-up message after NMT reset communication
  boot_attempts: 3
  heartbeat_producer_ms: 10    # ours; the drive consumes it:
  drive_heartbeat_consumer_ms: 50  # 0x1016:01; on loss 0x6007 = 3: the drive quick-stops
  drive_heartbeat_ms: 10       # 0x1017
  heartbeat_timeout_ms: 50     # our consumer of the drive's heartbeat
  sync_window_us: 800          # TPDOs after this from their SYNC are late (0x1007)
  lockstep_window_ms: 200      # simulated clock only: the lock-step wait for the TPDOs
  homing:                      # the encoder's zero, set before any loop (CiA 402 homing mode 6)
    # actual_position (0x6098 = 37, EPOS2 35): the operator placed the platform at neutral;
    # current_threshold_negative (-4) / _positive (-3): the drive runs to the hard stop at the
    # URDF limit, then back to neutral by 0x607C; none: the drive's counter as it is (checked)
    method: actual_position   # the virtual drive boots at neutral; current_threshold_negative homes it at its lower stop
    # stop_angle: -0.35        # [rad] the hard stop's ankle angle; default: the URDF limit on the method's side
    search_speed: 0.05         # [rad/s] of the ankle toward the stop (0x6099:01)
    zero_speed: 0.1            # [rad/s] of the ankle back to neutral (0x6099:02)
    acceleration: 0.5          # [rad/s^2] of the ankle (0x609A)
    current_threshold: 1.2     # [A] that marks the stop (0x30B2; EPOS2 0x2080)
    timeout_s: 30.0            # homing must be attained within this
  home_check:                  # after homing, drive switched on, before it is enabled:
    window_s: 0.1              # [s] of samples looked at
    max_rest_force: 20.0       # [N] max |F_s|: the platform unloaded
    max_motion: 0.005          # [rad] max - min of phi_l: at rest (and phi_l within the URDF limits)
  restart_after_power_cycle:   # after the safe stop of a drive power cycle (its boot-up in the loop):
    max_restarts: 0            # restarts per run (0: off; the drive's zero is restored from the last position)
    hold_s: 1.0                # [s] the home check's window before re-enabling: the ankle at rest, unloaded
    ramp_s: 1.0                # [s] the reference blends from the measured pose into its profile

sim:
  seed: 1
  drive_model: paper # paper: Table 1's velocity PI (Eq. 3); rig: a real EPOS (current and velocity loops)
  command_delay: 0    # the CANopen path itself delays the command by one SYNC
  substeps: 10        # integration sub-steps per sample (saturation resolved to 100 us)
  mode_switching:
    type: schedule
    times: [0.0, 5.0]
    modes: [resistive, passive]
  patient_torque:
    type: zero
  voluntary_torque: none      # none: as the paper (run_paper.yaml); patient: the simulated patient's own torque
  simulated_patient: simulated/table1_subject.yaml   # what the simulated person does of their own accord
  sensors:
    quantize: true
    potentiometer_noise: 0.0005   # [V] rms at the ADC input
    measurement_delay: 0          # samples (0 or 1); the virtual drive uses 0 (CANopen adds one)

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
    detector: paper         # paper: Eqs. 37-38, as run_paper.yaml; impedance: from the ankle's estimated stiffness
    initial: resistive
  reference:
    type: impedance
    trajectory:             # desired ankle angle [rad]
      type: sine
      amplitude: 0.2
      frequency: 0.25
