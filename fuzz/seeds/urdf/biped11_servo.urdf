<?xml version="1.0"?>
<!-- Written by bipedyn-core. Not in URDF: gravity (0 0 -9.80665) in the root frame. -->
<robot name="biped11-servo">
  <link name="torso">
    <inertial>
      <origin xyz="0 0 0.06" rpy="0 0 0"/>
      <mass value="0.6"/>
      <inertia ixx="0.00122" ixy="0" ixz="0" iyy="0.0008999999999999999" iyz="0" izz="0.00068"/>
    </inertial>
  </link>
  <link name="pelvis">
    <inertial>
      <origin xyz="0 0 0.01" rpy="0 0 0"/>
      <mass value="0.06"/>
      <inertia ixx="6.5e-6" ixy="0" ixz="0" iyy="0.000014500000000000002" iyz="0" izz="0.000017"/>
    </inertial>
  </link>
  <joint name="waist" type="revolute">
    <origin xyz="0 0 0" rpy="-3.141592653589793 0 1.5707963267948966"/>
    <parent link="torso"/>
    <child link="pelvis"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.7853981633974483" upper="0.7853981633974483" effort="1.5" velocity="5.2"/>
  </joint>
  <link name="left_hip_roll_link">
    <inertial>
      <origin xyz="0.015 0 0" rpy="0 0 0"/>
      <mass value="0.07"/>
      <inertia ixx="0.000011666666666666668" ixy="0" ixz="0" iyy="0.000014583333333333335" iyz="0" izz="7.583333333333333e-6"/>
    </inertial>
  </link>
  <joint name="left_hip_roll" type="revolute">
    <origin xyz="0.037 0 0" rpy="1.5707963267948966 -1.5707963267948966 0"/>
    <parent link="pelvis"/>
    <child link="left_hip_roll_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.0471975511965976" upper="0.8726646259971648" effort="1.5" velocity="5.2"/>
  </joint>
  <link name="left_hip_pitch_link">
    <inertial>
      <origin xyz="0.0375 0 0" rpy="0 0 0"/>
      <mass value="0.09"/>
      <inertia ixx="0.00001875" ixy="0" ixz="0" iyy="0.00005418749999999999" iyz="0" izz="0.0000489375"/>
    </inertial>
  </link>
  <joint name="left_hip_pitch" type="revolute">
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <parent link="left_hip_roll_link"/>
    <child link="left_hip_pitch_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.8726646259971648" upper="1.2217304763960306" effort="1.5" velocity="5.2"/>
  </joint>
  <link name="left_knee_link">
    <inertial>
      <origin xyz="0.03749999999999999 0 0" rpy="0 0 0"/>
      <mass value="0.08"/>
      <inertia ixx="0.000016666666666666667" ixy="0" ixz="0" iyy="0.00004816666666666666" iyz="0" izz="0.0000435"/>
    </inertial>
  </link>
  <joint name="left_knee" type="revolute">
    <origin xyz="0.075 0 0" rpy="0 0 0"/>
    <parent link="left_hip_pitch_link"/>
    <child link="left_knee_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="2.443460952792061" effort="1.5" velocity="5.2"/>
  </joint>
  <link name="left_ankle_pitch_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.07"/>
      <inertia ixx="0.000011666666666666668" ixy="0" ixz="0" iyy="7.583333333333333e-6" iyz="0" izz="0.000014583333333333335"/>
    </inertial>
  </link>
  <joint name="left_ankle_pitch" type="revolute">
    <origin xyz="0.075 0 0" rpy="0 0 0"/>
    <parent link="left_knee_link"/>
    <child link="left_ankle_pitch_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.8726646259971648" upper="1.2217304763960306" effort="1.5" velocity="5.2"/>
  </joint>
  <link name="left_ankle_roll_link">
    <inertial>
      <origin xyz="0.025999999999999995 0 -0.015" rpy="0 0 0"/>
      <mass value="0.06"/>
      <inertia ixx="0.000068" ixy="0" ixz="0" iyy="0.00005032000000000001" iyz="0" izz="0.000018319999999999997"/>
    </inertial>
  </link>
  <joint name="left_ankle_roll" type="revolute">
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <parent link="left_ankle_pitch_link"/>
    <child link="left_ankle_roll_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.0471975511965976" upper="0.8726646259971648" effort="1.5" velocity="5.2"/>
  </joint>
  <link name="right_hip_roll_link">
    <inertial>
      <origin xyz="0.015 0 0" rpy="0 0 0"/>
      <mass value="0.07"/>
      <inertia ixx="0.000011666666666666668" ixy="0" ixz="0" iyy="0.000014583333333333335" iyz="0" izz="7.583333333333333e-6"/>
    </inertial>
  </link>
  <joint name="right_hip_roll" type="revolute">
    <origin xyz="-0.037 0 0" rpy="-1.5707963267948966 -1.5707963267948966 0"/>
    <parent link="pelvis"/>
    <child link="right_hip_roll_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.0471975511965976" upper="0.8726646259971648" effort="1.5" velocity="5.2"/>
  </joint>
  <link name="right_hip_pitch_link">
    <inertial>
      <origin xyz="0.0375 0 0" rpy="0 0 0"/>
      <mass value="0.09"/>
      <inertia ixx="0.00001875" ixy="0" ixz="0" iyy="0.00005418749999999999" iyz="0" izz="0.0000489375"/>
    </inertial>
  </link>
  <joint name="right_hip_pitch" type="revolute">
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <parent link="right_hip_roll_link"/>
    <child link="right_hip_pitch_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.8726646259971648" upper="1.2217304763960306" effort="1.5" velocity="5.2"/>
  </joint>
  <link name="right_knee_link">
    <inertial>
      <origin xyz="0.03749999999999999 0 0" rpy="0 0 0"/>
      <mass value="0.08"/>
      <inertia ixx="0.000016666666666666667" ixy="0" ixz="0" iyy="0.00004816666666666666" iyz="0" izz="0.0000435"/>
    </inertial>
  </link>
  <joint name="right_knee" type="revolute">
    <origin xyz="0.075 0 0" rpy="0 0 0"/>
    <parent link="right_hip_pitch_link"/>
    <child link="right_knee_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="2.443460952792061" effort="1.5" velocity="5.2"/>
  </joint>
  <link name="right_ankle_pitch_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.07"/>
      <inertia ixx="0.000011666666666666668" ixy="0" ixz="0" iyy="7.583333333333333e-6" iyz="0" izz="0.000014583333333333335"/>
    </inertial>
  </link>
  <joint name="right_ankle_pitch" type="revolute">
    <origin xyz="0.075 0 0" rpy="0 0 0"/>
    <parent link="right_knee_link"/>
    <child link="right_ankle_pitch_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.8726646259971648" upper="1.2217304763960306" effort="1.5" velocity="5.2"/>
  </joint>
  <link name="right_ankle_roll_link">
    <inertial>
      <origin xyz="0.025999999999999995 0 0.015" rpy="0 0 0"/>
      <mass value="0.06"/>
      <inertia ixx="0.000068" ixy="0" ixz="0" iyy="0.00005032000000000001" iyz="0" izz="0.000018319999999999997"/>
    </inertial>
  </link>
  <joint name="right_ankle_roll" type="revolute">
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <parent link="right_ankle_pitch_link"/>
    <child link="right_ankle_roll_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.0471975511965976" upper="0.8726646259971648" effort="1.5" velocity="5.2"/>
  </joint>
  <link name="left_sole"/>
  <joint name="left_sole" type="fixed">
    <origin xyz="0.03 0 0" rpy="-3.141592653589793 1.5707963267948966 0"/>
    <parent link="left_ankle_roll_link"/>
    <child link="left_sole"/>
  </joint>
  <link name="right_sole"/>
  <joint name="right_sole" type="fixed">
    <origin xyz="0.03 0 0" rpy="0 -1.5707963267948966 0"/>
    <parent link="right_ankle_roll_link"/>
    <child link="right_sole"/>
  </joint>
</robot>
