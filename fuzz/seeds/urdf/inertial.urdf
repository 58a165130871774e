<?xml version="1.0"?>
<!-- Regression fixture: rotated <inertial> origins and a fixed child merged into its parent.
     Expected values (tests/urdf_import.rs) were computed independently in plain Python:
     I_link = R I_urdf R^T with R = Rz(yaw) Ry(pitch) Rx(roll), then the parallel-axis theorem. -->
<robot name="inertial_test">
  <link name="body">
    <inertial>
      <origin xyz="0.1 -0.2 0.3" rpy="0.3 -0.5 1.2"/>
      <mass value="2.5"/>
      <inertia ixx="0.4" ixy="0.01" ixz="-0.02" iyy="0.3" iyz="0.015" izz="0.2"/>
    </inertial>
    <visual>
      <geometry><box size="0.1 0.2 0.3"/></geometry>
    </visual>
  </link>
  <link name="tool">
    <inertial>
      <origin xyz="0.05 0 -0.1" rpy="0 0.7 0"/>
      <mass value="0.8"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.025"/>
    </inertial>
  </link>
  <joint name="tool_mount" type="fixed">
    <origin xyz="0 0.4 0.1" rpy="1.5707963267948966 0 0.4"/>
    <parent link="body"/>
    <child link="tool"/>
  </joint>
</robot>
