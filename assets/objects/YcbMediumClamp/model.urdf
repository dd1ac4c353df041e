<?xml version="1.0"?>
<!-- YcbMediumClamp: primitive stand-in written for pickmap. Bounding box 0.087x0.077x0.029 m, mass 0.059 kg. -->
<robot name="YcbMediumClamp">
  <link name="base_link">
    <contact>
      <lateral_friction value="0.8"/>
      <restitution value="0"/>
    </contact>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.059"/>
      <inertia ixx="3.32858e-05" ixy="0" ixz="0" iyy="4.13492e-05" iyz="0" izz="6.63652e-05"/>
    </inertial>
    <visual name="jaw_long">
      <origin xyz="0 0.0305 0" rpy="0 0 0"/>
      <geometry><box size="0.087 0.016 0.029"/></geometry>
      <material name="clamp_orange"><color rgba="0.95 0.55 0.08 1"/></material>
    </visual>
    <collision name="jaw_long">
      <origin xyz="0 0.0305 0" rpy="0 0 0"/>
      <geometry><box size="0.087 0.016 0.029"/></geometry>
    </collision>
    <visual name="jaw_short">
      <origin xyz="-0.0135 -0.0305 0" rpy="0 0 0"/>
      <geometry><box size="0.06 0.016 0.029"/></geometry>
      <material name="clamp_orange"><color rgba="0.95 0.55 0.08 1"/></material>
    </visual>
    <collision name="jaw_short">
      <origin xyz="-0.0135 -0.0305 0" rpy="0 0 0"/>
      <geometry><box size="0.06 0.016 0.029"/></geometry>
    </collision>
    <visual name="spine">
      <origin xyz="-0.0345 0 0" rpy="0 0 0"/>
      <geometry><box size="0.018 0.045 0.029"/></geometry>
      <material name="spine"><color rgba="0.12 0.12 0.12 1"/></material>
    </visual>
    <collision name="spine">
      <origin xyz="-0.0345 0 0" rpy="0 0 0"/>
      <geometry><box size="0.018 0.045 0.029"/></geometry>
    </collision>
  </link>
</robot>
