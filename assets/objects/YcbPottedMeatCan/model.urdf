<?xml version="1.0"?>
<!-- YcbPottedMeatCan: primitive stand-in written for pickmap. Bounding box 0.1x0.088x0.084 m, mass 0.37 kg. -->
<robot name="YcbPottedMeatCan">
  <link name="base_link">
    <contact>
      <lateral_friction value="0.8"/>
      <restitution value="0"/>
    </contact>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.37"/>
      <inertia ixx="0.000456333" ixy="0" ixz="0" iyy="0.000525893" iyz="0" izz="0.000547107"/>
    </inertial>
    <visual name="body">
      <origin xyz="0 0 -0.004" rpy="0 0 0"/>
      <geometry><box size="0.1 0.088 0.076"/></geometry>
      <material name="body"><color rgba="0.12 0.22 0.55 1"/></material>
    </visual>
    <collision name="body">
      <origin xyz="0 0 -0.004" rpy="0 0 0"/>
      <geometry><box size="0.1 0.088 0.076"/></geometry>
    </collision>
    <visual name="lid">
      <origin xyz="0 0 0.038" rpy="0 0 0"/>
      <geometry><box size="0.096 0.084 0.008"/></geometry>
      <material name="lid"><color rgba="0.95 0.8 0.15 1"/></material>
    </visual>
    <collision name="lid">
      <origin xyz="0 0 0.038" rpy="0 0 0"/>
      <geometry><box size="0.096 0.084 0.008"/></geometry>
    </collision>
  </link>
</robot>
