<?xml version="1.0"?>
<!-- YcbGelatinBox: primitive stand-in written for pickmap. Bounding box 0.073x0.069x0.087 m, mass 0.097 kg. -->
<robot name="YcbGelatinBox">
  <link name="base_link">
    <contact>
      <lateral_friction value="0.8"/>
      <restitution value="0"/>
    </contact>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.097"/>
      <inertia ixx="9.96675e-05" ixy="0" ixz="0" iyy="0.000104259" iyz="0" izz="8.15608e-05"/>
    </inertial>
    <visual name="box">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.073 0.069 0.087"/></geometry>
      <material name="box"><color rgba="0.72 0.06 0.12 1"/></material>
    </visual>
    <collision name="box">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.073 0.069 0.087"/></geometry>
    </collision>
  </link>
</robot>
