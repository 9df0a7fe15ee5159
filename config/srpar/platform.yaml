# SRPAR: SEA-based Robotic Platform for Ankle Rehabilitation.
# Table 1 of Jutinico et al. 2017, "Impedance Control for Robotic Rehabilitation: A Robust
# Markovian Approach", in SI units. Derived (Eq. 2):
#   rho = 2 pi / l = 2513.27 rad/m, M_meq = rho^2 (J_p + N_p^2 J_m) = 696.1 kg,
#   B_meq = rho^2 N_p^2 C_m = 72,520 N s/m.
name: srpar
sample_time: 0.001            # T_s [s]: the loop runs at 1 kHz

transmission:
  pulley_ratio: 2.0           # N_p [-], belt and pulleys 2:1
  screw_lead: 0.0025          # l [m], ballscrew lead
  jacobian: 0.03              # J ~ l_1 [m/rad], Eq. 6 linearised for |phi_l| < 0.35 rad
  nut_mass: 0.0               # M_t [kg], Table 1: ~0
  nut_damping: 0.0            # B_t [N s/m], Table 1: ~0
  pulley_inertia: 0.000055    # J_p [kg m^2]
  pulley_damping: 0.0         # C_p [N m s/rad], Table 1: ~0

motor:
  model: Maxon RE 40 (150 W, graphite brushes)
  inertia: 0.0000138          # J_m [kg m^2]
  damping: 0.00287            # C_m [N m s/rad]
  torque_constant: 0.0302     # K_t [N m/A]

spring:
  stiffness: 320000.0         # K_s [N/m], the pair of steel springs

platform:
  inertia: 0.0013             # J_plat [kg m^2]; must equal the foot link's axis inertia in the URDF
  damping: 3.5                # C_plat [N m s/rad]

drive:
  model: Maxon EPOS, profile velocity mode
  velocity_kp: 30.42          # K_p [A/(rad/s)], Table 1
  # K_i [A/rad]. Table 1 prints "1.23 A s/rad", the same unit as K_p, which cannot be right for
  # an integral gain. Read as 1.23 A/(rad ms) = 1230 A/rad: then K_i/K_p = 40.4 rad/s, which is
  # the -40.45 pole of the paper's own Eq. 53 (README, errata), i.e. the value the authors used.
  velocity_ki: 1230.0
  # [A]: EPOS2 70/10 peak current. With Table 1's C_m the paper's 2,000 rpm identification
  # chirp (Sec. 2.3) alone needs C_m w / K_t = 0.00287 * 209.4 / 0.0302 = 19.9 A.
  current_limit: 25.0
  max_speed: 523.6            # [rad/s] = 5,000 rpm, M_u of Eq. 52
  quick_stop_deceleration: 5236.0  # [rad/s^2]: 5,000 rpm to standstill in 0.1 s

sensors:
  motor_encoder:
    counts_per_rev: 2000      # 500-line quadrature encoder on the RE 40 (x4)
  spring_potentiometer:       # logarithmic slide potentiometer between the springs (Sec. 2)
    supply_voltage: 5.0       # V_s [V]
    travel: 0.010             # [m], centred at zero deflection: +-5 mm = +-1600 N
    taper_base: 10.0          # V/V_s = (b^u - 1)/(b - 1); calibrate per rig
    adc_bits: 12

urdf:
  file: ../urdf/srpar.urdf
  ankle_joint: ankle
  foot_link: foot_plate
