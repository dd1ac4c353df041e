<?xml version="1.0"?>
<!-- YcbTomatoSoupCan: primitive stand-in written for pickmap. Bounding box 0.066x0.066x0.1 m, mass 0.35 kg. -->
<robot name="YcbTomatoSoupCan">
  <link name="base_link">
    <contact>
      <lateral_friction value="0.8"/>
      <restitution value="0"/>
    </contact>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.35"/>
      <inertia ixx="0.000418717" ixy="0" ixz="0" iyy="0.000418717" iyz="0" izz="0.0002541"/>
    </inertial>
    <visual name="body">
      <origin xyz="0 0 -0.004" rpy="0 0 0"/>
      <geometry><cylinder radius="0.033" length="0.092"/></geometry>
      <material name="body"><color rgba="0.8 0.14 0.1 1"/></material>
    </visual>
    <collision name="body">
      <origin xyz="0 0 -0.004" rpy="0 0 0"/>
      <geometry><cylinder radius="0.033" length="0.092"/></geometry>
    </collision>
    <visual name="lid">
      <origin xyz="0 0 0.046" rpy="0 0 0"/>
      <geometry><cylinder radius="0.033" length="0.008"/></geometry>
      <material name="lid"><color rgba="0.85 0.75 0.35 1"/></material>
    </visual>
    <collision name="lid">
      <origin xyz="0 0 0.046" rpy="0 0 0"/>
      <geometry><cylinder radius="0.033" length="0.008"/></geometry>
    </collision>
  </link>
</robot>
