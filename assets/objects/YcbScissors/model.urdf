<?xml version="1.0"?>
<!-- YcbScissors: primitive stand-in written for pickmap. Bounding box 0.205x0.088x0.02 m, mass 0.082 kg. -->
<robot name="YcbScissors">
  <link name="base_link">
    <contact>
      <lateral_friction value="0.8"/>
      <restitution value="0"/>
    </contact>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.082"/>
      <inertia ixx="5.56507e-05" ixy="0" ixz="0" iyy="0.000289904" iyz="0" izz="0.000340088"/>
    </inertial>
    <visual name="ring_left">
      <origin xyz="-0.0805 -0.022 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.022" length="0.02"/></geometry>
      <material name="handle_black"><color rgba="0.16 0.16 0.22 1"/></material>
    </visual>
    <collision name="ring_left">
      <origin xyz="-0.0805 -0.022 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.022" length="0.02"/></geometry>
    </collision>
    <visual name="ring_right">
      <origin xyz="-0.0805 0.022 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.022" length="0.02"/></geometry>
      <material name="handle_black"><color rgba="0.16 0.16 0.22 1"/></material>
    </visual>
    <collision name="ring_right">
      <origin xyz="-0.0805 0.022 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.022" length="0.02"/></geometry>
    </collision>
    <visual name="blades">
      <origin xyz="0.022 0 -0.007" rpy="0 0 0"/>
      <geometry><box size="0.161 0.016 0.006"/></geometry>
      <material name="blades"><color rgba="0.45 0.47 0.52 1"/></material>
    </visual>
    <collision name="blades">
      <origin xyz="0.022 0 -0.007" rpy="0 0 0"/>
      <geometry><box size="0.161 0.016 0.006"/></geometry>
    </collision>
  </link>
</robot>
