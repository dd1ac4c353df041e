<?xml version="1.0"?>
<!-- YcbMasterChefCan: primitive stand-in written for pickmap. Bounding box 0.099x0.099x0.14 m, mass 0.4 kg. -->
<robot name="YcbMasterChefCan">
  <link name="base_link">
    <contact>
      <lateral_friction value="0.8"/>
      <restitution value="0"/>
    </contact>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="0.000980033" ixy="0" ixz="0" iyy="0.000980033" iyz="0" izz="0.0006534"/>
    </inertial>
    <visual name="body">
      <origin xyz="0 0 -0.004" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0495" length="0.132"/></geometry>
      <material name="body"><color rgba="0.2 0.45 0.82 1"/></material>
    </visual>
    <collision name="body">
      <origin xyz="0 0 -0.004" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0495" length="0.132"/></geometry>
    </collision>
    <visual name="lid">
      <origin xyz="0 0 0.066" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0495" length="0.008"/></geometry>
      <material name="lid"><color rgba="0.85 0.75 0.35 1"/></material>
    </visual>
    <collision name="lid">
      <origin xyz="0 0 0.066" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0495" length="0.008"/></geometry>
    </collision>
  </link>
</robot>
