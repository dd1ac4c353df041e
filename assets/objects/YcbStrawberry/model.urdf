<?xml version="1.0"?>
<!-- YcbStrawberry: primitive stand-in written for pickmap. Bounding box 0.041x0.053x0.045 m, mass 0.02 kg. -->
<robot name="YcbStrawberry">
  <link name="base_link">
    <contact>
      <lateral_friction value="0.8"/>
      <restitution value="0"/>
    </contact>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="8.05667e-06" ixy="0" ixz="0" iyy="6.17667e-06" iyz="0" izz="7.48333e-06"/>
    </inertial>
    <visual name="berry">
      <origin xyz="0 -0.006 -0.002" rpy="0 0 0"/>
      <geometry><sphere radius="0.0205"/></geometry>
      <material name="berry_red"><color rgba="0.9 0.14 0.24 1"/></material>
    </visual>
    <collision name="berry">
      <origin xyz="0 -0.006 -0.002" rpy="0 0 0"/>
      <geometry><sphere radius="0.0205"/></geometry>
    </collision>
    <visual name="tip">
      <origin xyz="0 0.0135 -0.002" rpy="0 0 0"/>
      <geometry><sphere radius="0.013"/></geometry>
      <material name="berry_red"><color rgba="0.9 0.14 0.24 1"/></material>
    </visual>
    <collision name="tip">
      <origin xyz="0 0.0135 -0.002" rpy="0 0 0"/>
      <geometry><sphere radius="0.013"/></geometry>
    </collision>
    <visual name="calyx">
      <origin xyz="0 -0.008 0.0195" rpy="0 0 0"/>
      <geometry><cylinder radius="0.012" length="0.006"/></geometry>
      <material name="calyx"><color rgba="0.2 0.6 0.2 1"/></material>
    </visual>
    <collision name="calyx">
      <origin xyz="0 -0.008 0.0195" rpy="0 0 0"/>
      <geometry><cylinder radius="0.012" length="0.006"/></geometry>
    </collision>
  </link>
</robot>
