<?xml version="1.0"?>
<!-- FourByThree SEA joint 1 (Ghidini et al., Table 10): a motor with harmonic drive, a series
     spring, and the link. URDF has no elastic element, so motor and link are two revolute
     joints about the same axis; the spring between them (k, h) lives in
     config/fourbythree/joint1.yaml. seactl reads joint1's limits and the link's inertia about the
     axis, J_l = 0.650 kg m^2 without payload; a payload file adds its own. -->
<robot name="fourbythree_joint1">
  <link name="base_link"/>

  <!-- Motor rotor and harmonic drive, reflected to the output: J_m of Table 10. -->
  <link name="joint1_motor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.883024" ixy="0" ixz="0" iyy="0.883024" iyz="0" izz="0.883024"/>
    </inertial>
  </link>

  <!-- The link and everything downstream of it in the tested configuration (Table 10). The paper
       gives its inertia about the axis only; mass and centre are not used by seactl, so the
       inertia is written about the axis with the centre on it (the 1 kg satisfies the format). -->
  <link name="joint1_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.650" ixy="0" ixz="0" iyy="0.650" iyz="0" izz="0.650"/>
    </inertial>
  </link>

  <!-- Limits are not in the paper: the range covers its 0 to pi/2 trapezoid with margin, and the
       effort equals the drive limit of joint1.yaml; change both per rig. -->
  <joint name="joint1_motor_axis" type="continuous">
    <parent link="base_link"/>
    <child link="joint1_motor"/>
    <axis xyz="0 0 1"/>
  </joint>

  <joint name="joint1" type="revolute">
    <parent link="joint1_motor"/>
    <child link="joint1_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.0" upper="2.0" effort="40.0" velocity="3.0"/>
  </joint>
</robot>
