# The therapist's prescription for the subject of Jutinico et al. 2017 (patients/table1_subject.yaml
# is the patient *model*: the ankle per mode, the Markov chain, what the design and the estimators
# use). This file is what a therapist sets for the patient's session, and only narrows the device:
# seactl checks it at load against the URDF (config/urdf/srpar.urdf, joint 'ankle': +-0.35 rad,
# 48 N m, 3.47 rad/s) and the spring.
name: table1_subject_session
patient: table1_subject      # the patient file's `name` this is written for

# The ankle angle phi_l [rad] as the URDF's joint 'ankle' measures it about its axis (0 1 0), the
# code's ankle angle, neutral 0; lower is the negative side. The paper gives no range; 0.30 rad
# (17 deg) each side keeps 0.05 rad between the prescribed edge (a compliant stop) and the
# device's (the quick stop), and holds Table 3's 0.2 rad exercise with 0.1 rad to spare.
range_of_motion:
  lower: -0.30
  upper: 0.30

# |J F_s| [N m], the torque the spring puts on the foot plate (the one interaction torque the rig
# measures). The session asks at most K_v x the range (15 x 0.6 = 9 N m) plus the wall's 3.2 N m
# at its edge; 20 N m holds that and the paper's 100 N force tests (3 N m), under the device's 48.
max_interaction_torque: 20.0

# |w_l| [rad/s]: Table 3's exercise peaks at 0.2 x 2 pi x 0.25 = 0.31 rad/s; 2 rad/s lets the
# patient move six times faster, under the device's 3.47 rad/s.
max_ankle_speed: 2.0

impedance:      # Eq. 22, Table 3's first test
  stiffness: 15.0       # K_v [N m/rad]
  damping: 0.0          # B_v [N m s/rad]

# Within `margin` of each edge the stiffness rises from 0 to `stiffness` at the edge (torque
# K_w d^2 / (2 m) at a depth d, 3.2 N m at the edge), so the patient feels the edge coming before
# the supervisor stops. K_v + K_w = 95 N m/rad: within a third of the spring as the ankle sees
# it (K_s J^2 / 3 = 320000 x 0.03^2 / 3 = 96 N m/rad), the stiffest the rig design's force loop
# renders on the limpest patient without a limit cycle (measured onset ~110 N m/rad).
virtual_wall:
  margin: 0.08          # m [rad]: the wall begins at +-0.22 rad, beyond the exercise's 0.2
  stiffness: 80.0       # K_w [N m/rad] at the edge
