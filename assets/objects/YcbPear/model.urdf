<?xml version="1.0"?>
<!-- YcbPear: primitive stand-in written for pickmap. Bounding box 0.066x0.104x0.066 m, mass 0.18 kg. -->
<robot name="YcbPear">
  <link name="base_link">
    <contact>
      <lateral_friction value="0.8"/>
      <restitution value="0"/>
    </contact>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.18"/>
      <inertia ixx="0.00022758" ixy="0" ixz="0" iyy="0.00013068" iyz="0" izz="0.00022758"/>
    </inertial>
    <visual name="bottom">
      <origin xyz="0 -0.019 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.033"/></geometry>
      <material name="pear_green"><color rgba="0.62 0.76 0.22 1"/></material>
    </visual>
    <collision name="bottom">
      <origin xyz="0 -0.019 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.033"/></geometry>
    </collision>
    <visual name="top">
      <origin xyz="0 0.028 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.024"/></geometry>
      <material name="pear_green"><color rgba="0.62 0.76 0.22 1"/></material>
    </visual>
    <collision name="top">
      <origin xyz="0 0.028 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.024"/></geometry>
    </collision>
  </link>
</robot>
