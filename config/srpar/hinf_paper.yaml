# H-infinity force controller K_c(s): force error [N] -> motor velocity command [rad/s].
# Eq. 53 of Jutinico et al. 2017, printed coefficients kept exactly; designed there on Eq. 48.
# gamma not printed; ||[w_e S; w_u K S]||_inf = 1.2476 on eq48_printed, unstable with it at 1 kHz.
name: hinf_paper
plant: eq48_printed         # the design plant
continuous:
  num: [2780000000.0, 2180000000000.0, 69500000000000.0, 69500000000.0]
  den: [1.0, 5520000.0, 334000000000.0, 13500000000000.0, 4300000.0]
output_limit: 523.6         # M_u [rad/s]
