<?xml version="1.0"?>
<!-- Parallel-jaw gripper written for pickmap, in the manner of a Robotiq 2F-85.
     Frame: the flange; +z points out of the flange (down when the arm is at home).
     The palm ends 0.06 m above the tool tip, so the homework's grasp height (5 cm under the top) clears it.
     Each finger slides 0 to 0.0425 m (opening 0 to 0.085 m between the pads); the right finger mimics the left.
     The pads are 0.022 m wide and 0.0375 m tall, centred on the tool tip 0.15 m below the flange;
     a finger frame sits on its pad's inner face. -->
<robot name="gripper">
  <material name="gripper_dark"><color rgba="0.16 0.16 0.18 1"/></material>
  <material name="finger_metal"><color rgba="0.56 0.58 0.62 1"/></material>
  <material name="pad_rubber"><color rgba="0.08 0.08 0.08 1"/></material>

  <link name="palm">
    <inertial><origin xyz="0 0 0.06"/><mass value="0.5"/><inertia ixx="0.0005" ixy="0" ixz="0" iyy="0.0005" iyz="0" izz="0.0004"/></inertial>
    <visual name="coupling">
      <origin xyz="0 0 0.005"/>
      <geometry><cylinder radius="0.0375" length="0.01"/></geometry>
      <material name="finger_metal"/>
    </visual>
    <visual name="body">
      <origin xyz="0 0 0.04"/>
      <geometry><cylinder radius="0.04" length="0.06"/></geometry>
      <material name="gripper_dark"/>
    </visual>
    <visual name="rail">
      <origin xyz="0 0 0.08"/>
      <geometry><box size="0.125 0.03 0.02"/></geometry>
      <material name="gripper_dark"/>
    </visual>
    <collision name="body">
      <origin xyz="0 0 0.035"/>
      <geometry><cylinder radius="0.04" length="0.07"/></geometry>
    </collision>
    <collision name="rail">
      <origin xyz="0 0 0.08"/>
      <geometry><box size="0.125 0.03 0.02"/></geometry>
    </collision>
  </link>

  <joint name="tool_tip_joint" type="fixed">
    <origin xyz="0 0 0.15"/>
    <parent link="palm"/>
    <child link="tool_tip"/>
  </joint>
  <link name="tool_tip"/>

  <joint name="left_finger_joint" type="prismatic">
    <origin xyz="0 0 0"/>
    <parent link="palm"/>
    <child link="left_finger"/>
    <axis xyz="-1 0 0"/>
    <limit lower="0" upper="0.0425" effort="40" velocity="0.1"/>
  </joint>
  <link name="left_finger">
    <contact>
      <lateral_friction value="1.0"/>
      <restitution value="0"/>
    </contact>
    <inertial><origin xyz="-0.008 0 0.14"/><mass value="0.2"/><inertia ixx="0.00008" ixy="0" ixz="0" iyy="0.00008" iyz="0" izz="0.00002"/></inertial>
    <visual name="bar">
      <origin xyz="-0.01 0 0.1244"/>
      <geometry><box size="0.008 0.022 0.0888"/></geometry>
      <material name="finger_metal"/>
    </visual>
    <visual name="pad">
      <origin xyz="-0.003 0 0.15"/>
      <geometry><box size="0.006 0.022 0.0375"/></geometry>
      <material name="pad_rubber"/>
    </visual>
    <collision name="bar">
      <origin xyz="-0.01 0 0.1244"/>
      <geometry><box size="0.008 0.022 0.0888"/></geometry>
    </collision>
    <collision name="pad">
      <origin xyz="-0.003 0 0.15"/>
      <geometry><box size="0.006 0.022 0.0375"/></geometry>
    </collision>
  </link>

  <joint name="right_finger_joint" type="prismatic">
    <origin xyz="0 0 0"/>
    <parent link="palm"/>
    <child link="right_finger"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.0425" effort="40" velocity="0.1"/>
    <mimic joint="left_finger_joint" multiplier="1" offset="0"/>
  </joint>
  <link name="right_finger">
    <contact>
      <lateral_friction value="1.0"/>
      <restitution value="0"/>
    </contact>
    <inertial><origin xyz="0.008 0 0.14"/><mass value="0.2"/><inertia ixx="0.00008" ixy="0" ixz="0" iyy="0.00008" iyz="0" izz="0.00002"/></inertial>
    <visual name="bar">
      <origin xyz="0.01 0 0.1244"/>
      <geometry><box size="0.008 0.022 0.0888"/></geometry>
      <material name="finger_metal"/>
    </visual>
    <visual name="pad">
      <origin xyz="0.003 0 0.15"/>
      <geometry><box size="0.006 0.022 0.0375"/></geometry>
      <material name="pad_rubber"/>
    </visual>
    <collision name="bar">
      <origin xyz="0.01 0 0.1244"/>
      <geometry><box size="0.008 0.022 0.0888"/></geometry>
    </collision>
    <collision name="pad">
      <origin xyz="0.003 0 0.15"/>
      <geometry><box size="0.006 0.022 0.0375"/></geometry>
    </collision>
  </link>
</robot>
