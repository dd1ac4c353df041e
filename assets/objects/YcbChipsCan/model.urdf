<?xml version="1.0"?>
<!-- YcbChipsCan: primitive stand-in written for pickmap. Bounding box 0.079x0.079x0.24 m, mass 0.205 kg. -->
<robot name="YcbChipsCan">
  <link name="base_link">
    <contact>
      <lateral_friction value="0.8"/>
      <restitution value="0"/>
    </contact>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.205"/>
      <inertia ixx="0.00109062" ixy="0" ixz="0" iyy="0.00109062" iyz="0" izz="0.000213234"/>
    </inertial>
    <visual name="body">
      <origin xyz="0 0 -0.004" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0395" length="0.232"/></geometry>
      <material name="body"><color rgba="0.78 0.1 0.12 1"/></material>
    </visual>
    <collision name="body">
      <origin xyz="0 0 -0.004" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0395" length="0.232"/></geometry>
    </collision>
    <visual name="lid">
      <origin xyz="0 0 0.116" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0395" length="0.008"/></geometry>
      <material name="lid"><color rgba="0.9 0.72 0.2 1"/></material>
    </visual>
    <collision name="lid">
      <origin xyz="0 0 0.116" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0395" length="0.008"/></geometry>
    </collision>
  </link>
</robot>
