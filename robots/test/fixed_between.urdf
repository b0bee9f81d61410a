<?xml version="1.0"?>
<!-- ntvarm test robot: fixed joints (and a massless frame) between the moving joints j1, j2, j3. -->
<robot name="fixed_between">
  <link name="base">
  </link>
  <joint name="j1" type="revolute">
    <parent link="base"/>
    <child link="l1"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" velocity="5" effort="50"/>
  </joint>
  <link name="l1">
    <inertial>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.004"/>
    </inertial>
  </link>
  <joint name="l1_to_bracket" type="fixed">
    <parent link="l1"/>
    <child link="bracket"/>
    <origin xyz="0 0 0.2" rpy="0 0.3 0"/>
  </joint>
  <link name="bracket">
    <inertial>
      <origin xyz="0.02 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.002"/>
    </inertial>
  </link>
  <joint name="bracket_to_plate" type="fixed">
    <parent link="bracket"/>
    <child link="plate"/>
    <origin xyz="0.05 0 0" rpy="0.2 0 0"/>
  </joint>
  <link name="plate">
    <inertial>
      <origin xyz="0 0 0.01" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.0005" ixy="0" ixz="0" iyy="0.0005" iyz="0" izz="0.0009"/>
    </inertial>
  </link>
  <joint name="j2" type="revolute">
    <parent link="plate"/>
    <child link="l2"/>
    <origin xyz="0 0 0.03" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" velocity="5" effort="30"/>
  </joint>
  <link name="l2">
    <inertial>
      <origin xyz="0.2 0 0" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/>
    </inertial>
  </link>
  <joint name="l2_to_l2b" type="fixed">
    <parent link="l2"/>
    <child link="l2b"/>
    <origin xyz="0.4 0 0" rpy="0 0 0.5"/>
  </joint>
  <link name="l2b">
  </link>
  <joint name="j3" type="revolute">
    <parent link="l2b"/>
    <child link="l3"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3" upper="3" velocity="5" effort="10"/>
  </joint>
  <link name="l3">
    <inertial>
      <origin xyz="0.05 0.01 0" rpy="0 0 0"/>
      <mass value="0.8"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.003" iyz="0" izz="0.003"/>
    </inertial>
  </link>
</robot>
