<?xml version="1.0"?>
<!-- The ground, written for pickmap: a 4 x 4 m slab whose top is z = 0. -->
<robot name="ground">
  <link name="ground">
    <contact>
      <lateral_friction value="0.8"/>
      <restitution value="0"/>
    </contact>
    <visual name="slab">
      <origin xyz="0 0 -0.01"/>
      <geometry><box size="4 4 0.02"/></geometry>
      <material name="floor"><color rgba="0.42 0.39 0.35 1"/></material>
    </visual>
    <collision name="slab">
      <origin xyz="0 0 -0.01"/>
      <geometry><box size="4 4 0.02"/></geometry>
    </collision>
  </link>
</robot>
