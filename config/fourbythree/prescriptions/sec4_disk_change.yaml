# The task of Sec. 4 of Ghidini et al. on joint 1: the trapezoid 0 -> 1.5708 -> 0 rad with the
# 0.5 kg disk, the 2 kg disk mounted during the dwell at 1.5708 rad. What an integrator
# prescribes for this task, apart from the joint's model (../joint1.yaml) and the run's timing:
# the payloads and when they change, and the limits the supervisor keeps for it. Each only
# narrows the device's (the URDF's, ../../urdf/fourbythree_joint1.urdf, joint 'joint1':
# +-2.0 rad, 40 N m, 3.0 rad/s); seactl checks it at load.
name: sec4_disk_change
joint: fourbythree_joint1    # the joint file's `name` this is written for

# The link angle q [rad]. The task moves within [0, 1.5708]; 0.25 rad below and 0.09 above
# leave room for the cascade's overshoot (1.584 rad at most measured at the upper waypoint, the
# 5 kg disk on frozen gains), and the 0.34 rad to the URDF's edge is where the braking stop that
# the range's fault asks for comes to rest: from max_link_speed on the run's braking
# deceleration (4 rad/s^2) it needs pi v^2 / (4 a) = 0.332 rad (checked at load).
range_of_motion:
  lower: -0.25
  upper: 1.66

# |tau_s| [N m], the spring torque the joint measures, k (theta - q): what the link is pushed
# with. The task's own peaks at 12.3 N m measured (17.3 N m in the trapezoid experiment with the
# 5 kg disk on frozen gains; the backlash's half-width adds up to 5.5 N m to the measured
# torque); 20 N m, half the URDF's 40, is the torque above which the link is taken to be pushed
# on (a collision): the quick stop, torque off, so the spring unwinds.
max_spring_torque: 20.0

# |dq| [rad/s], the estimator's link speed: the trapezoid cruises at 1.0 (the estimate peaks at
# 1.10 in this run, 1.15 with the 5 kg disk on frozen gains); 1.3 is above that and well below
# the URDF's 3.0.
max_link_speed: 1.3

payload: ../payloads/disk_0.5kg.yaml   # mounted at the start (Table 11: J_l = 0.740 kg m^2)
payload_schedule:                      # the changes the task plans, announced to the controller
  - {time: 3.0, payload: ../payloads/disk_2kg.yaml}
