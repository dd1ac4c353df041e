<?xml version="1.0"?>
<!-- YcbFoamBrick: primitive stand-in written for pickmap. Bounding box 0.077x0.092x0.055 m, mass 0.028 kg. -->
<robot name="YcbFoamBrick">
  <link name="base_link">
    <contact>
      <lateral_friction value="0.8"/>
      <restitution value="0"/>
    </contact>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.028"/>
      <inertia ixx="2.68077e-05" ixy="0" ixz="0" iyy="2.08927e-05" iyz="0" izz="3.35837e-05"/>
    </inertial>
    <visual name="brick">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.077 0.092 0.055"/></geometry>
      <material name="brick"><color rgba="0.9 0.42 0.25 1"/></material>
    </visual>
    <collision name="brick">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.077 0.092 0.055"/></geometry>
    </collision>
  </link>
</robot>
