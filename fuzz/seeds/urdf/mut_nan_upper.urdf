<?xml version="1.0"?>
<!-- Every supported joint type in one chain; forward kinematics of "foot" has a closed form
     (tests/urdf_import.rs). Joints are listed child-first to exercise the ordering. -->
<robot name="mixed">
  <link name="base">
    <inertial>
      <mass value="3"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/>
    </inertial>
  </link>
  <link name="l1"/>
  <link name="l2">
    <inertial>
      <origin xyz="0.2 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/>
    </inertial>
  </link>
  <link name="l3"/>
  <link name="foot">
    <inertial>
      <origin xyz="0 0 -0.05"/>
      <mass value="0.5"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/>
    </inertial>
  </link>
  <link name="sole"/>
  <joint name="ankle" type="continuous">
    <origin xyz="0 0.5 0"/>
    <parent link="l2"/>
    <child link="l3"/>
    <axis xyz="0 2 0"/>
    <limit effort="30" velocity="4"/>
  </joint>
  <joint name="yaw" type="revolute">
    <origin xyz="0 0 1"/>
    <parent link="base"/>
    <child link="l1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5" upper="nan" effort="50" velocity="3"/>
  </joint>
  <joint name="slide" type="prismatic">
    <origin xyz="1 0 0" rpy="0 0 1.5707963267948966"/>
    <parent link="l1"/>
    <child link="l2"/>
    <axis xyz="1 0 0"/>
  </joint>
  <joint name="foot_fixed" type="fixed">
    <origin xyz="0 0 -0.5"/>
    <parent link="l3"/>
    <child link="foot"/>
  </joint>
  <joint name="sole_fixed" type="fixed">
    <origin xyz="0 0 -0.1" rpy="0 0 0.3"/>
    <parent link="foot"/>
    <child link="sole"/>
  </joint>
</robot>
