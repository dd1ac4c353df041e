<?xml version="1.0"?>
<!-- YcbHammer: primitive stand-in written for pickmap. Bounding box 0.13x0.33x0.034 m, mass 0.4 kg. -->
<robot name="YcbHammer">
  <link name="base_link">
    <contact>
      <lateral_friction value="0.8"/>
      <restitution value="0"/>
    </contact>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="0.00366853" ixy="0" ixz="0" iyy="0.000601867" iyz="0" izz="0.00419333"/>
    </inertial>
    <visual name="handle">
      <origin xyz="0 -0.015 -0.004" rpy="0 0 0"/>
      <geometry><box size="0.028 0.3 0.026"/></geometry>
      <material name="handle"><color rgba="0.62 0.42 0.2 1"/></material>
    </visual>
    <collision name="handle">
      <origin xyz="0 -0.015 -0.004" rpy="0 0 0"/>
      <geometry><box size="0.028 0.3 0.026"/></geometry>
    </collision>
    <visual name="head">
      <origin xyz="0 0.15 0" rpy="0 0 0"/>
      <geometry><box size="0.13 0.03 0.034"/></geometry>
      <material name="head"><color rgba="0.28 0.29 0.32 1"/></material>
    </visual>
    <collision name="head">
      <origin xyz="0 0.15 0" rpy="0 0 0"/>
      <geometry><box size="0.13 0.03 0.034"/></geometry>
    </collision>
  </link>
</robot>
