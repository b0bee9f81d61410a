<?xml version="1.0"?>
<!-- ntvarm test robot: the arm of gripper_arm.urdf with both fingers welded 0.02 m open (the same bodies as gripper_arm.urdf with its finger joints locked at 0.02). -->
<robot name="arm7">
  <link name="arm_base">
  </link>
  <joint name="arm_joint1" type="revolute">
    <parent link="arm_base"/>
    <child link="arm_link1"/>
    <origin xyz="0 0 0.33" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8" upper="2.8" velocity="2.2" effort="87"/>
  </joint>
  <link name="arm_link1">
    <inertial>
      <origin xyz="0 -0.03 -0.06" rpy="0 0 0"/>
      <mass value="4.0"/>
      <inertia ixx="0.04" ixy="0.001" ixz="0" iyy="0.038" iyz="0" izz="0.012"/>
    </inertial>
  </link>
  <joint name="arm_joint2" type="revolute">
    <parent link="arm_link1"/>
    <child link="arm_link2"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8" upper="2.8" velocity="2.2" effort="87"/>
  </joint>
  <link name="arm_link2">
    <inertial>
      <origin xyz="0 -0.07 0.03" rpy="0 0 0"/>
      <mass value="3.5"/>
      <inertia ixx="0.03" ixy="-0.002" ixz="0" iyy="0.012" iyz="0" izz="0.028"/>
    </inertial>
  </link>
  <joint name="arm_joint3" type="revolute">
    <parent link="arm_link2"/>
    <child link="arm_link3"/>
    <origin xyz="0 -0.31 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8" upper="2.8" velocity="2.2" effort="87"/>
  </joint>
  <link name="arm_link3">
    <inertial>
      <origin xyz="0.04 0.02 -0.05" rpy="0 0 0"/>
      <mass value="3.0"/>
      <inertia ixx="0.022" ixy="0.0015" ixz="0" iyy="0.02" iyz="0" izz="0.009"/>
    </inertial>
  </link>
  <joint name="arm_joint4" type="revolute">
    <parent link="arm_link3"/>
    <child link="arm_link4"/>
    <origin xyz="0.08 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8" upper="2.8" velocity="2.2" effort="87"/>
  </joint>
  <link name="arm_link4">
    <inertial>
      <origin xyz="-0.04 0.06 0.02" rpy="0 0 0"/>
      <mass value="2.5"/>
      <inertia ixx="0.018" ixy="0.001" ixz="0" iyy="0.008" iyz="0" izz="0.017"/>
    </inertial>
  </link>
  <joint name="arm_joint5" type="revolute">
    <parent link="arm_link4"/>
    <child link="arm_link5"/>
    <origin xyz="-0.08 0.38 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8" upper="2.8" velocity="2.6" effort="12"/>
  </joint>
  <link name="arm_link5">
    <inertial>
      <origin xyz="0 0.03 -0.09" rpy="0 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="0.02" ixy="-0.0008" ixz="0" iyy="0.018" iyz="0" izz="0.005"/>
    </inertial>
  </link>
  <joint name="arm_joint6" type="revolute">
    <parent link="arm_link5"/>
    <child link="arm_link6"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8" upper="2.8" velocity="2.6" effort="12"/>
  </joint>
  <link name="arm_link6">
    <inertial>
      <origin xyz="0.05 -0.01 0.01" rpy="0 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.004" ixy="0.0004" ixz="0" iyy="0.006" iyz="0" izz="0.007"/>
    </inertial>
  </link>
  <joint name="arm_joint7" type="revolute">
    <parent link="arm_link6"/>
    <child link="arm_link7"/>
    <origin xyz="0.09 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8" upper="2.8" velocity="2.6" effort="12"/>
  </joint>
  <link name="arm_link7">
    <inertial>
      <origin xyz="0.01 0.01 0.05" rpy="0 0 0"/>
      <mass value="0.6"/>
      <inertia ixx="0.0012" ixy="0.0001" ixz="0" iyy="0.0011" iyz="0" izz="0.0009"/>
    </inertial>
  </link>
  <joint name="hand_mount" type="fixed">
    <parent link="arm_link7"/>
    <child link="hand"/>
    <origin xyz="0 0 0.107" rpy="0 0 -0.7853981633974483"/>
  </joint>
  <link name="hand">
    <inertial>
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <mass value="0.7"/>
      <inertia ixx="0.0023" ixy="0.0" ixz="0" iyy="0.0005" iyz="0" izz="0.0021"/>
    </inertial>
  </link>
  <joint name="tcp_mount" type="fixed">
    <parent link="hand"/>
    <child link="tcp"/>
    <origin xyz="0 0 0.103" rpy="0 0 0"/>
  </joint>
  <link name="tcp">
  </link>
  <joint name="finger_left_weld" type="fixed">
    <parent link="hand"/>
    <child link="finger_left"/>
    <origin xyz="0 0.02 0.058" rpy="0 0 0"/>
  </joint>
  <link name="finger_left">
    <inertial>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="2.4e-05" ixy="0" ixz="0" iyy="2.3e-05" iyz="0" izz="5e-06"/>
    </inertial>
  </link>
  <joint name="finger_right_weld" type="fixed">
    <parent link="hand"/>
    <child link="finger_right"/>
    <origin xyz="0 -0.02 0.058" rpy="0 0 3.141592653589793"/>
  </joint>
  <link name="finger_right">
    <inertial>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="2.4e-05" ixy="0" ixz="0" iyy="2.3e-05" iyz="0" izz="5e-06"/>
    </inertial>
  </link>
</robot>
