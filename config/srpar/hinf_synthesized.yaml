# H-infinity force controller K_c(s): force error [N] -> motor velocity command [rad/s].
# tools/hinf/hinf_synthesis.py: control.mixsyn (Eqs. 49-52) on physical_fixed, gamma = 0.794424;
# plant integrator moved to -3.142e-05 for the synthesis; reduced from order 4 to 1 (loop change ||Delta T||_inf = 1.4e-03).
name: hinf_synthesized
plant: physical_fixed       # the design plant
continuous:
  num: [0.621386812429, 1.949983609671369e-05]
  den: [1.0, 0.0003141592653575842]
output_limit: 523.6         # M_u [rad/s]
