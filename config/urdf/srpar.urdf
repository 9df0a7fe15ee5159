<?xml version="1.0"?>
<!-- SRPAR ankle platform (Jutinico et al. 2017). seactl reads from here the ankle joint's limits
     (for the supervisor) and the foot plate's inertia about the ankle axis, which must equal
     J_plat of Table 1 (config/srpar/platform.yaml checks it on load). -->
<robot name="srpar">
  <link name="base_link"/>

  <!-- The foot plate rotates about the ankle axis (dorsi/plantarflexion, y). The paper neglects
       gravity because the plate's centre of mass is close to the axis (Sec. 2.1); it gives no
       mass, and seactl uses none: the 1 kg below only satisfies the URDF format. -->
  <link name="foot_plate">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.0013" ixy="0" ixz="0" iyy="0.0013" iyz="0" izz="0.0013"/>
    </inertial>
  </link>

  <!-- Limits:
       position: |phi_l| < 0.35 rad, the range over which Eq. 6 is linearised;
       velocity: 5,000 rpm of motor through rho N_p = 5026.5 rad/m and J = 0.03 m/rad:
                 523.6 / 5026.5 / 0.03 = 3.47 rad/s;
       effort:   the spring force at the potentiometer's end of travel times J:
                 K_s * 5 mm * 0.03 m/rad = 320000 * 0.005 * 0.03 = 48 N m. -->
  <joint name="ankle" type="revolute">
    <parent link="base_link"/>
    <child link="foot_plate"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.35" upper="0.35" effort="48.0" velocity="3.47"/>
  </joint>
</robot>
