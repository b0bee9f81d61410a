<?xml version="1.0"?>
<!-- ntvarm test robot: a continuous turntable, a prismatic lift and a revolute wrist. -->
<robot name="continuous_prismatic">
  <link name="base">
  </link>
  <joint name="turntable" type="continuous">
    <parent link="base"/>
    <child link="column"/>
    <origin xyz="0 0 0.05" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit velocity="3" effort="40"/>
  </joint>
  <link name="column">
    <inertial>
      <origin xyz="0 0 0.2" rpy="0 0 0"/>
      <mass value="3.0"/>
      <inertia ixx="0.05" ixy="0" ixz="0" iyy="0.05" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <joint name="lift" type="prismatic">
    <parent link="column"/>
    <child link="carriage"/>
    <origin xyz="0.1 0 0.3" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.2" upper="0.2" velocity="0.5" effort="200"/>
  </joint>
  <link name="carriage">
    <inertial>
      <origin xyz="0.1 0 0" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.004" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <joint name="wrist" type="revolute">
    <parent link="carriage"/>
    <child link="tool_link"/>
    <origin xyz="0.3 0 0" rpy="0 1.5707963267948966 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" velocity="4" effort="10"/>
  </joint>
  <link name="tool_link">
    <inertial>
      <origin xyz="0 0.05 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.002"/>
    </inertial>
  </link>
</robot>
