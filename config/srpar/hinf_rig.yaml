# H-infinity force controller K_c(s): force error [N] -> motor velocity command [rad/s].
# tools/hinf/hinf_synthesis.py --rig: control.mixsyn on the velocity-source plant (fixed mode) with 3 samples of delay, gamma = 1.4296;
# weights: f_b = 11.0 Hz, M_s = 6.0 dB, command roll-off above 50.0 Hz; reduced from order 10 to 7 (README, The rig design).
name: hinf_rig
plant: srpar_rig            # the design plant
continuous:
  num: [0.0669911396528443, 608.54171807931, 2169363.165076824, 3921221364.9774027, 3780896306961.3335, 1609759623199882.8, 5.254045796735672e+16, 3033937095237.0933]
  den: [1.0, 4279.0740819747525, 8065022.713436448, 7825137961.838562, 3733106894862.56, 1005578757059767.2, 1384672900767207.2, 477894173734856.1]
output_limit: 523.6         # M_u [rad/s]
