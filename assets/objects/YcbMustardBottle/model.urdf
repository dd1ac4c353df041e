<?xml version="1.0"?>
<!-- YcbMustardBottle: primitive stand-in written for pickmap. Bounding box 0.099x0.059x0.19 m, mass 0.3 kg. -->
<robot name="YcbMustardBottle">
  <link name="base_link">
    <contact>
      <lateral_friction value="0.8"/>
      <restitution value="0"/>
    </contact>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.000989525" ixy="0" ixz="0" iyy="0.00114752" iyz="0" izz="0.00033205"/>
    </inertial>
    <visual name="body">
      <origin xyz="0 0 -0.02" rpy="0 0 0"/>
      <geometry><box size="0.099 0.059 0.15"/></geometry>
      <material name="body"><color rgba="1 0.78 0.05 1"/></material>
    </visual>
    <collision name="body">
      <origin xyz="0 0 -0.02" rpy="0 0 0"/>
      <geometry><box size="0.099 0.059 0.15"/></geometry>
    </collision>
    <visual name="neck">
      <origin xyz="0 0 0.066" rpy="0 0 0"/>
      <geometry><cylinder radius="0.018" length="0.022"/></geometry>
      <material name="body"><color rgba="1 0.78 0.05 1"/></material>
    </visual>
    <collision name="neck">
      <origin xyz="0 0 0.066" rpy="0 0 0"/>
      <geometry><cylinder radius="0.018" length="0.022"/></geometry>
    </collision>
    <visual name="cap">
      <origin xyz="0 0 0.086" rpy="0 0 0"/>
      <geometry><cylinder radius="0.014" length="0.018"/></geometry>
      <material name="cap"><color rgba="0.85 0.1 0.1 1"/></material>
    </visual>
    <collision name="cap">
      <origin xyz="0 0 0.086" rpy="0 0 0"/>
      <geometry><cylinder radius="0.014" length="0.018"/></geometry>
    </collision>
  </link>
</robot>
