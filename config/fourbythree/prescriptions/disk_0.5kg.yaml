# Joint 1 with the 0.5 kg disk throughout, no payload change: the open-loop identification run
# (../run_open_loop.yaml). Its limits as in sec4_disk_change.yaml (the reasons are there); an
# open-loop torque profile has no braking stop (nothing to brake with), so its range-of-motion
# fault is the quick stop.
name: disk_0.5kg
joint: fourbythree_joint1

range_of_motion:
  lower: -0.25
  upper: 1.66
max_spring_torque: 20.0
max_link_speed: 1.3

payload: ../payloads/disk_0.5kg.yaml
