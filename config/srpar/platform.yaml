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
  # Table 1's J_m (138 g cm^2) and K_t (30.2 mN m/A) are those of the 24 V winding, maxon order
  # number 148866; its data sheet gives the rest (check them against the rig's motor plate).
  winding:
    resistance: 0.299          # R [ohm], terminal resistance
    inductance: 0.0000823      # L [H], terminal inductance 0.0823 mH
    rated_current: 5.77        # [A], max continuous current ("nominal current")
    thermal_time_constant: 41.6  # [s], of the winding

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
  # [rad/s^2] PVM's profile acceleration and deceleration (0x6083/0x6084, written at configure
  # on an EPOS2): what the motor can do at the peak current, K_t i_peak / J_eq =
  # 0.0302 * 25 / 2.755e-5 = 27,400 rad/s^2 (262,000 rpm/s), so that the profile never slows a
  # set-point the current limit would allow. The EPOS2's factory value, 10,000 rpm/s
  # (1,047 rad/s^2), would take 48 ms to reach 50 rad/s: a force loop could not run on it.
  profile_acceleration: 27400.0
  # The drive's loops as an EPOS2 70/10 runs them (its data sheet: PI current controller sampled
  # at 10 kHz, PI speed controller at 1 kHz, 24 V here, the motor's nominal voltage). Table 1's
  # K_p = 30.42 A/(rad/s), read in SI, would put the velocity crossover at
  # K_p K_t / J_eq = 30.42 * 0.0302 / 2.755e-5 = 33,000 rad/s (5.3 kHz), beyond a 1 kHz sampled
  # loop and beyond the current loop: it cannot be SI for a real drive (it matches the
  # ~33,000 1/s velocity-loop pole of the paper's idealized Eq. 3 model, which we keep as
  # sim.drive_model: paper). The rig-like gains are designed here, J_eq = M_meq / (rho N_p)^2
  # = 2.755e-5 kg m^2 at the motor:
  #   current loop: crossover w_i = 2 pi 800 Hz (45 deg of 10 kHz sampling lag left),
  #     K_p,i = L w_i = 0.41 V/A, K_i,i = R w_i = 1503 V/(A s) (the zero cancels the L/R pole);
  #   velocity loop: crossover w_v = 2 pi 60 Hz, K_p,v = w_v J_eq / K_t = 0.344 A/(rad/s),
  #     K_i,v = K_p,v w_v / 4 = 32.4 A/rad; the velocity from 2000 counts/rev differenced at
  #     1 kHz (3.14 rad/s per count) through a 250 Hz low-pass.
  rig_loops:
    supply_voltage: 24.0
    current_loop_rate: 10000.0
    velocity_loop_rate: 1000.0
    current_kp: 0.41
    current_ki: 1503.0
    velocity_kp: 0.344
    velocity_ki: 32.4
    velocity_filter: 250.0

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
