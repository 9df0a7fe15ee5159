# FourByThree SEA joint 1: Eq. 1 and Table 10 of Ghidini et al., "Robust Tuning Rules for
# Series Elastic Actuator PID Cascade Controllers", SI units.
# Reduced values (Eq. 6, sqrt(k/J_m) = 28.858 rad/s): h^ = 0.3097 (Table 10 prints 0.301, see
# the README), f_m^ = 0.2734, J_l^ = 0.736 without payload.
name: fourbythree_joint1
sample_time: 0.001      # [s]

motor:
  inertia: 0.883024          # J_m [kg m^2], motor + harmonic drive
  viscous_friction: 6.966257 # f_m [N m s/rad]
  coulomb_friction: 2.3      # C_m [N m], Sec. 4 (a model mismatch for the tuning rules)

spring:
  stiffness: 735.343764      # k [N m/rad]
  damping: 7.8928            # h [N m s/rad]

backlash: 0.015              # total width [rad], Sec. 4 ("around 1 deg")

drive:
  max_torque: 40.0           # [N m]; not in the paper, equals the URDF effort limit
  # The motor behind the torque drive: what backend: epos (a maxon EPOS4 in CST, mode 10) needs
  # to convert torques to per mille of the motor's rated torque (README, "EPOS backend"). Not in
  # the paper (its current loop is an FPGA's): an illustrative brushless motor through a
  # harmonic drive; a rig's own values go here and into the EPOS's motor data (EPOS Studio).
  gear_ratio: 100.0          # N: motor-shaft turns per turn of theta (the harmonic drive)
  motor_rated_torque: 0.2    # [N m] at the motor shaft: 0x6076; 1 per mille = 0.02 N m at theta
  motor_torque_constant: 0.05  # [N m/A] at the motor shaft: current = tau / (N K_t)
  # The winding's thermal time constant, for the supervisor's I2t watchdog (the rated current is
  # motor_rated_torque / motor_torque_constant = 4 A). Illustrative like the rest of this motor:
  # maxon's brushless motors of this torque class list 10-40 s; a rig's own motor sheet goes here.
  motor_thermal_time_constant: 20.0  # [s]

sensors:
  motor_encoder:             # after the harmonic drive (Sec. 4)
    counts_per_rev: 131072   # 17 bit; not in the paper
  link_encoder:              # after the spring
    counts_per_rev: 131072

urdf:
  file: ../urdf/fourbythree_joint1.urdf
  joint: joint1
  link: joint1_link
