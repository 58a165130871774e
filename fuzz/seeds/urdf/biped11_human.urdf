<?xml version="1.0"?>
<!-- Written by bipedyn-core. Not in URDF: gravity (0 0 -9.80665) in the root frame. -->
<robot name="biped11-human-1.75m-70kg">
  <link name="torso">
    <inertial>
      <origin xyz="0 0 0.31550399999999995" rpy="0 0 0"/>
      <mass value="42.196"/>
      <inertia ixx="2.636912442802175" ixy="0" ixz="0" iyy="2.636912442802175" iyz="0" izz="0.3910201077404158"/>
    </inertial>
  </link>
  <link name="pelvis"/>
  <joint name="waist" type="revolute">
    <origin xyz="0 0 0" rpy="-3.141592653589793 0 1.5707963267948966"/>
    <parent link="torso"/>
    <child link="pelvis"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.7853981633974483" upper="0.7853981633974483" effort="105" velocity="10"/>
  </joint>
  <link name="left_hip_roll_link"/>
  <joint name="left_hip_roll" type="revolute">
    <origin xyz="0.167125 0 0" rpy="1.5707963267948966 -1.5707963267948966 0"/>
    <parent link="pelvis"/>
    <child link="left_hip_roll_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.0471975511965976" upper="0.8726646259971648" effort="140" velocity="10"/>
  </joint>
  <link name="left_hip_pitch_link">
    <inertial>
      <origin xyz="0.17557312500000002 0 0" rpy="0 0 0"/>
      <mass value="9.912"/>
      <inertia ixx="0.04045219539138751" ixy="0" ixz="0" iyy="0.19722472327188761" iyz="0" izz="0.19722472327188761"/>
    </inertial>
  </link>
  <joint name="left_hip_pitch" type="revolute">
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <parent link="left_hip_roll_link"/>
    <child link="left_hip_pitch_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.8726646259971648" upper="1.2217304763960306" effort="210" velocity="10"/>
  </joint>
  <link name="left_knee_link">
    <inertial>
      <origin xyz="0.18920474999999992 0 0" rpy="0 0 0"/>
      <mass value="3.0309999999999997"/>
      <inertia ixx="0.005844301216550997" ixy="0" ixz="0" iyy="0.03538992896423773" iyz="0" izz="0.033994015034678984"/>
    </inertial>
  </link>
  <joint name="left_knee" type="revolute">
    <origin xyz="0.4287500000000001 0 0" rpy="0 0 0"/>
    <parent link="left_hip_pitch_link"/>
    <child link="left_knee_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="2.443460952792061" effort="210" velocity="10"/>
  </joint>
  <link name="left_ankle_pitch_link"/>
  <joint name="left_ankle_pitch" type="revolute">
    <origin xyz="0.43049999999999994 0 0" rpy="0 0 0"/>
    <parent link="left_knee_link"/>
    <child link="left_ankle_pitch_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.8726646259971648" upper="1.2217304763960306" effort="175" velocity="10"/>
  </joint>
  <link name="left_ankle_roll_link">
    <inertial>
      <origin xyz="0.03412499999999996 0 -0.050939" rpy="0 0 0"/>
      <mass value="0.9590000000000001"/>
      <inertia ixx="0.004481755159196001" ixy="0" ixz="0" iyy="0.004072996615100001" iyz="0" izz="0.001043338541504"/>
    </inertial>
  </link>
  <joint name="left_ankle_roll" type="revolute">
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <parent link="left_ankle_pitch_link"/>
    <child link="left_ankle_roll_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.0471975511965976" upper="0.8726646259971648" effort="105" velocity="10"/>
  </joint>
  <link name="right_hip_roll_link"/>
  <joint name="right_hip_roll" type="revolute">
    <origin xyz="-0.167125 0 0" rpy="-1.5707963267948966 -1.5707963267948966 0"/>
    <parent link="pelvis"/>
    <child link="right_hip_roll_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.0471975511965976" upper="0.8726646259971648" effort="140" velocity="10"/>
  </joint>
  <link name="right_hip_pitch_link">
    <inertial>
      <origin xyz="0.17557312500000002 0 0" rpy="0 0 0"/>
      <mass value="9.912"/>
      <inertia ixx="0.04045219539138751" ixy="0" ixz="0" iyy="0.19722472327188761" iyz="0" izz="0.19722472327188761"/>
    </inertial>
  </link>
  <joint name="right_hip_pitch" type="revolute">
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <parent link="right_hip_roll_link"/>
    <child link="right_hip_pitch_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.8726646259971648" upper="1.2217304763960306" effort="210" velocity="10"/>
  </joint>
  <link name="right_knee_link">
    <inertial>
      <origin xyz="0.18920474999999992 0 0" rpy="0 0 0"/>
      <mass value="3.0309999999999997"/>
      <inertia ixx="0.005844301216550997" ixy="0" ixz="0" iyy="0.03538992896423773" iyz="0" izz="0.033994015034678984"/>
    </inertial>
  </link>
  <joint name="right_knee" type="revolute">
    <origin xyz="0.4287500000000001 0 0" rpy="0 0 0"/>
    <parent link="right_hip_pitch_link"/>
    <child link="right_knee_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="2.443460952792061" effort="210" velocity="10"/>
  </joint>
  <link name="right_ankle_pitch_link"/>
  <joint name="right_ankle_pitch" type="revolute">
    <origin xyz="0.43049999999999994 0 0" rpy="0 0 0"/>
    <parent link="right_knee_link"/>
    <child link="right_ankle_pitch_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.8726646259971648" upper="1.2217304763960306" effort="175" velocity="10"/>
  </joint>
  <link name="right_ankle_roll_link">
    <inertial>
      <origin xyz="0.03412499999999996 0 0.050939" rpy="0 0 0"/>
      <mass value="0.9590000000000001"/>
      <inertia ixx="0.004481755159196001" ixy="0" ixz="0" iyy="0.004072996615100001" iyz="0" izz="0.001043338541504"/>
    </inertial>
  </link>
  <joint name="right_ankle_roll" type="revolute">
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <parent link="right_ankle_pitch_link"/>
    <child link="right_ankle_roll_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.0471975511965976" upper="0.8726646259971648" effort="105" velocity="10"/>
  </joint>
  <link name="left_sole"/>
  <joint name="left_sole" type="fixed">
    <origin xyz="0.06825000000000003 0 0" rpy="-3.141592653589793 1.5707963267948966 0"/>
    <parent link="left_ankle_roll_link"/>
    <child link="left_sole"/>
  </joint>
  <link name="right_sole"/>
  <joint name="right_sole" type="fixed">
    <origin xyz="0.06825000000000003 0 0" rpy="0 -1.5707963267948966 0"/>
    <parent link="right_ankle_roll_link"/>
    <child link="right_sole"/>
  </joint>
</robot>
