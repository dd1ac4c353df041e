<?xml version="1.0"?>
<!-- YcbBanana: primitive stand-in written for pickmap. Bounding box 0.19x0.08x0.04 m, mass 0.066 kg. -->
<robot name="YcbBanana">
  <link name="base_link">
    <contact>
      <lateral_friction value="0.8"/>
      <restitution value="0"/>
    </contact>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.066"/>
      <inertia ixx="4.4e-05" ixy="0" ixz="0" iyy="0.00020735" iyz="0" izz="0.00023375"/>
    </inertial>
    <visual name="segment0">
      <origin xyz="-0.06 -0.0072 0" rpy="0 1.5708 0.706426"/>
      <geometry><capsule radius="0.02" length="0.0394381"/></geometry>
      <material name="banana_yellow"><color rgba="0.93 0.83 0.28 1"/></material>
    </visual>
    <collision name="segment0">
      <origin xyz="-0.06 -0.0072 0" rpy="0 1.5708 0.706426"/>
      <geometry><capsule radius="0.02" length="0.0394381"/></geometry>
    </collision>
    <visual name="segment1">
      <origin xyz="-0.03 0.012 0" rpy="0 1.5708 0.403281"/>
      <geometry><capsule radius="0.02" length="0.0326166"/></geometry>
      <material name="banana_yellow"><color rgba="0.93 0.83 0.28 1"/></material>
    </visual>
    <collision name="segment1">
      <origin xyz="-0.03 0.012 0" rpy="0 1.5708 0.403281"/>
      <geometry><capsule radius="0.02" length="0.0326166"/></geometry>
    </collision>
    <visual name="segment2">
      <origin xyz="0 0.0184 0" rpy="0 1.5708 0"/>
      <geometry><capsule radius="0.02" length="0.03"/></geometry>
      <material name="banana_yellow"><color rgba="0.93 0.83 0.28 1"/></material>
    </visual>
    <collision name="segment2">
      <origin xyz="0 0.0184 0" rpy="0 1.5708 0"/>
      <geometry><capsule radius="0.02" length="0.03"/></geometry>
    </collision>
    <visual name="segment3">
      <origin xyz="0.03 0.012 0" rpy="0 1.5708 -0.403281"/>
      <geometry><capsule radius="0.02" length="0.0326166"/></geometry>
      <material name="banana_yellow"><color rgba="0.93 0.83 0.28 1"/></material>
    </visual>
    <collision name="segment3">
      <origin xyz="0.03 0.012 0" rpy="0 1.5708 -0.403281"/>
      <geometry><capsule radius="0.02" length="0.0326166"/></geometry>
    </collision>
    <visual name="segment4">
      <origin xyz="0.06 -0.0072 0" rpy="0 1.5708 -0.706426"/>
      <geometry><capsule radius="0.02" length="0.0394381"/></geometry>
      <material name="banana_yellow"><color rgba="0.93 0.83 0.28 1"/></material>
    </visual>
    <collision name="segment4">
      <origin xyz="0.06 -0.0072 0" rpy="0 1.5708 -0.706426"/>
      <geometry><capsule radius="0.02" length="0.0394381"/></geometry>
    </collision>
  </link>
</robot>
