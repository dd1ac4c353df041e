<?xml version="1.0"?>
<!-- YcbTennisBall: primitive stand-in written for pickmap. Bounding box 0.064x0.064x0.064 m, mass 0.058 kg. -->
<robot name="YcbTennisBall">
  <link name="base_link">
    <contact>
      <lateral_friction value="0.8"/>
      <restitution value="0"/>
    </contact>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.058"/>
      <inertia ixx="3.95947e-05" ixy="0" ixz="0" iyy="3.95947e-05" iyz="0" izz="3.95947e-05"/>
    </inertial>
    <visual name="ball">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.032"/></geometry>
      <material name="ball"><color rgba="0.8 0.95 0.2 1"/></material>
    </visual>
    <collision name="ball">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.032"/></geometry>
    </collision>
  </link>
</robot>
