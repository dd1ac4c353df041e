<?xml version="1.0"?>
<!-- The tote, written for pickmap: outer 0.665 x 0.88 x 0.20 m, open at the top, floor top at z = 0.012.
     Frame: centre of the footprint on the ground. Walls 0.015 m thick. -->
<robot name="tote">
  <material name="tote_grey"><color rgba="0.66 0.68 0.7 1"/></material>
  <link name="tote">
    <contact>
      <lateral_friction value="0.8"/>
      <restitution value="0"/>
    </contact>
    <inertial>
      <origin xyz="0 0 0.05"/>
      <mass value="5"/>
      <inertia ixx="0.36" ixy="0" ixz="0" iyy="0.2" iyz="0" izz="0.5"/>
    </inertial>
    <visual name="floor">
      <origin xyz="0 0 0.006"/>
      <geometry><box size="0.665 0.88 0.012"/></geometry>
      <material name="tote_grey"/>
    </visual>
    <collision name="floor">
      <origin xyz="0 0 0.006"/>
      <geometry><box size="0.665 0.88 0.012"/></geometry>
    </collision>
    <visual name="wall_near">
      <origin xyz="-0.325 0 0.106"/>
      <geometry><box size="0.015 0.88 0.188"/></geometry>
      <material name="tote_grey"/>
    </visual>
    <collision name="wall_near">
      <origin xyz="-0.325 0 0.106"/>
      <geometry><box size="0.015 0.88 0.188"/></geometry>
    </collision>
    <visual name="wall_far">
      <origin xyz="0.325 0 0.106"/>
      <geometry><box size="0.015 0.88 0.188"/></geometry>
      <material name="tote_grey"/>
    </visual>
    <collision name="wall_far">
      <origin xyz="0.325 0 0.106"/>
      <geometry><box size="0.015 0.88 0.188"/></geometry>
    </collision>
    <visual name="wall_left">
      <origin xyz="0 -0.4325 0.106"/>
      <geometry><box size="0.635 0.015 0.188"/></geometry>
      <material name="tote_grey"/>
    </visual>
    <collision name="wall_left">
      <origin xyz="0 -0.4325 0.106"/>
      <geometry><box size="0.635 0.015 0.188"/></geometry>
    </collision>
    <visual name="wall_right">
      <origin xyz="0 0.4325 0.106"/>
      <geometry><box size="0.635 0.015 0.188"/></geometry>
      <material name="tote_grey"/>
    </visual>
    <collision name="wall_right">
      <origin xyz="0 0.4325 0.106"/>
      <geometry><box size="0.635 0.015 0.188"/></geometry>
    </collision>
  </link>
</robot>
