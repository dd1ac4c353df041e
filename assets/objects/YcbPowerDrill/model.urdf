<?xml version="1.0"?>
<!-- YcbPowerDrill: primitive stand-in written for pickmap. Bounding box 0.165x0.124x0.188 m, mass 0.4 kg. -->
<robot name="YcbPowerDrill">
  <link name="base_link">
    <contact>
      <lateral_friction value="0.8"/>
      <restitution value="0"/>
    </contact>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="0.00169067" ixy="0" ixz="0" iyy="0.00208563" iyz="0" izz="0.00142003"/>
    </inertial>
    <visual name="battery">
      <origin xyz="-0.02 0 -0.0715" rpy="0 0 0"/>
      <geometry><box size="0.1 0.124 0.045"/></geometry>
      <material name="battery"><color rgba="0.13 0.13 0.14 1"/></material>
    </visual>
    <collision name="battery">
      <origin xyz="-0.02 0 -0.0715" rpy="0 0 0"/>
      <geometry><box size="0.1 0.124 0.045"/></geometry>
    </collision>
    <visual name="handle">
      <origin xyz="-0.03 0 -0.004" rpy="0 0 0"/>
      <geometry><box size="0.04 0.05 0.09"/></geometry>
      <material name="drill_teal"><color rgba="0.1 0.55 0.55 1"/></material>
    </visual>
    <collision name="handle">
      <origin xyz="-0.03 0 -0.004" rpy="0 0 0"/>
      <geometry><box size="0.04 0.05 0.09"/></geometry>
    </collision>
    <visual name="body">
      <origin xyz="0 0 0.063" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.031" length="0.165"/></geometry>
      <material name="drill_teal"><color rgba="0.1 0.55 0.55 1"/></material>
    </visual>
    <collision name="body">
      <origin xyz="0 0 0.063" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.031" length="0.165"/></geometry>
    </collision>
  </link>
</robot>
