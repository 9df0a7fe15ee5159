# RR-DMJLS gain table, written by `seactl design rrdmjls` from design_rrdmjls.yaml.
# Do not edit: the runtime recomputes the hash of its own design inputs and the digest
# of this file's content, and refuses a table that matches neither.
# Rows: u = K x, x = [x_1, F_s, phi_m, phi_l, x_int].
kind: rrdmjls_gain_table
content_hash: "fnv1a64:3be499b3294c31df"
inputs_hash: "fnv1a64:1d562ed4b26e27d4"
reading: velocity_source   # x_1 = -K_s J w_l
gains:
  fixed: [-0.0072881355932203386, -2.7966101694915255, 3.3629620773701054e-20, 8.6884194825441734e-22, 11.084745762711865]
  resistive: [-0.0072512647554806063, -11.146711635750421, 1.4781665275773548e-18, 1.2141652613827993, 75.008431703204039]
  passive: [-0.0065318162663295411, -16.723556679308892, 2.559580427465251e-18, 1.5170670037926677, 79.393173198482941]
convergence:
  converged: true
  iterations: 23593
  final_relative_change: 9.9944685370886981e-13
  tolerance: 9.9999999999999998e-13
mean_square_stability:
  reduced_radius: 0.98823845505246521
  full_radius: 0.999999999999995
  removed_states: 1
