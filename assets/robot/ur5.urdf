<?xml version="1.0"?>
<!-- UR5 written for pickmap. Joint origins realise the standard DH parameters
       d = [0.089159, 0, 0, 0.10915, 0.09465, 0.0823], a = [0, -0.425, -0.39225, 0, 0, 0],
       alpha = [pi/2, 0, 0, pi/2, -pi/2, 0]:
     each joint turns about its own z; the origin of joint i+1 in link i is Trans(a_i, 0, d_i) Rx(alpha_i).
     Link frames are therefore the DH frames, and the visuals (cylinders, capsules) are placed to look like a UR5:
     the DH model folds the real arm's sideways offsets (0.13585, -0.1197, 0.093) into d4, so the tubes
     sit at those offsets along the joint axes. The base stands on a 0.4 m mount. -->
<robot name="ur5">
  <material name="ur_grey"><color rgba="0.78 0.8 0.83 1"/></material>
  <material name="ur_blue"><color rgba="0.22 0.47 0.78 1"/></material>
  <material name="mount_dark"><color rgba="0.25 0.25 0.27 1"/></material>

  <link name="mount">
    <visual name="pedestal">
      <origin xyz="0 0 0.2"/>
      <geometry><cylinder radius="0.08" length="0.4"/></geometry>
      <material name="mount_dark"/>
    </visual>
    <collision name="pedestal">
      <origin xyz="0 0 0.2"/>
      <geometry><cylinder radius="0.08" length="0.4"/></geometry>
    </collision>
  </link>
  <joint name="mount_joint" type="fixed">
    <origin xyz="0 0 0.4" rpy="0 0 0"/>
    <parent link="mount"/>
    <child link="base_link"/>
  </joint>

  <link name="base_link">
    <inertial><origin xyz="0 0 0.02"/><mass value="4"/><inertia ixx="0.0061" ixy="0" ixz="0" iyy="0.0061" iyz="0" izz="0.01125"/></inertial>
    <visual name="base">
      <origin xyz="0 0 0.02"/>
      <geometry><cylinder radius="0.075" length="0.04"/></geometry>
      <material name="ur_grey"/>
    </visual>
    <collision name="base">
      <origin xyz="0 0 0.02"/>
      <geometry><cylinder radius="0.075" length="0.04"/></geometry>
    </collision>
  </link>

  <joint name="shoulder_pan_joint" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="shoulder_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.2832" upper="6.2832" effort="150" velocity="3.15"/>
  </joint>
  <link name="shoulder_link">
    <inertial><origin xyz="0 0 0.07"/><mass value="3.7"/><inertia ixx="0.0103" ixy="0" ixz="0" iyy="0.0103" iyz="0" izz="0.0067"/></inertial>
    <visual name="shoulder_column">
      <origin xyz="0 0 0.065"/>
      <geometry><cylinder radius="0.06" length="0.09"/></geometry>
      <material name="ur_grey"/>
    </visual>
    <visual name="shoulder_cap">
      <origin xyz="0 0.06 0.089159" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.061" length="0.02"/></geometry>
      <material name="ur_blue"/>
    </visual>
    <collision name="shoulder_column">
      <origin xyz="0 0 0.065"/>
      <geometry><cylinder radius="0.06" length="0.09"/></geometry>
    </collision>
  </link>

  <joint name="shoulder_lift_joint" type="revolute">
    <origin xyz="0 0 0.089159" rpy="1.5707963267948966 0 0"/>
    <parent link="shoulder_link"/>
    <child link="upper_arm_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.2832" upper="6.2832" effort="150" velocity="3.15"/>
  </joint>
  <link name="upper_arm_link">
    <inertial><origin xyz="-0.2125 0 0.13585"/><mass value="8.393"/><inertia ixx="0.0151" ixy="0" ixz="0" iyy="0.1338" iyz="0" izz="0.1338"/></inertial>
    <visual name="shoulder_housing">
      <origin xyz="0 0 0.07"/>
      <geometry><cylinder radius="0.06" length="0.14"/></geometry>
      <material name="ur_grey"/>
    </visual>
    <visual name="upper_arm_tube">
      <origin xyz="-0.2125 0 0.13585" rpy="0 1.5707963267948966 0"/>
      <geometry><capsule radius="0.045" length="0.425"/></geometry>
      <material name="ur_grey"/>
    </visual>
    <visual name="elbow_housing">
      <origin xyz="-0.425 0 0.085"/>
      <geometry><cylinder radius="0.05" length="0.14"/></geometry>
      <material name="ur_blue"/>
    </visual>
    <collision name="shoulder_housing">
      <origin xyz="0 0 0.07"/>
      <geometry><cylinder radius="0.06" length="0.14"/></geometry>
    </collision>
    <collision name="upper_arm_tube">
      <origin xyz="-0.2125 0 0.13585" rpy="0 1.5707963267948966 0"/>
      <geometry><capsule radius="0.045" length="0.425"/></geometry>
    </collision>
    <collision name="elbow_housing">
      <origin xyz="-0.425 0 0.085"/>
      <geometry><cylinder radius="0.05" length="0.14"/></geometry>
    </collision>
  </link>

  <joint name="elbow_joint" type="revolute">
    <origin xyz="-0.425 0 0" rpy="0 0 0"/>
    <parent link="upper_arm_link"/>
    <child link="forearm_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.1416" upper="3.1416" effort="150" velocity="3.15"/>
  </joint>
  <link name="forearm_link">
    <inertial><origin xyz="-0.196 0 0.01615"/><mass value="2.275"/><inertia ixx="0.0026" ixy="0" ixz="0" iyy="0.0312" iyz="0" izz="0.0312"/></inertial>
    <visual name="forearm_tube">
      <origin xyz="-0.196125 0 0.01615" rpy="0 1.5707963267948966 0"/>
      <geometry><capsule radius="0.038" length="0.39225"/></geometry>
      <material name="ur_grey"/>
    </visual>
    <visual name="wrist_1_housing">
      <origin xyz="-0.39225 0 0.06"/>
      <geometry><cylinder radius="0.045" length="0.11"/></geometry>
      <material name="ur_grey"/>
    </visual>
    <collision name="forearm_tube">
      <origin xyz="-0.196125 0 0.01615" rpy="0 1.5707963267948966 0"/>
      <geometry><capsule radius="0.038" length="0.39225"/></geometry>
    </collision>
    <collision name="wrist_1_housing">
      <origin xyz="-0.39225 0 0.06"/>
      <geometry><cylinder radius="0.045" length="0.11"/></geometry>
    </collision>
  </link>

  <joint name="wrist_1_joint" type="revolute">
    <origin xyz="-0.39225 0 0" rpy="0 0 0"/>
    <parent link="forearm_link"/>
    <child link="wrist_1_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.2832" upper="6.2832" effort="28" velocity="3.2"/>
  </joint>
  <link name="wrist_1_link">
    <inertial><origin xyz="0 0 0.10915"/><mass value="1.219"/><inertia ixx="0.0021" ixy="0" ixz="0" iyy="0.0021" iyz="0" izz="0.0021"/></inertial>
    <visual name="wrist_2_housing">
      <origin xyz="0 0 0.10915" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.045" length="0.11"/></geometry>
      <material name="ur_blue"/>
    </visual>
    <collision name="wrist_2_housing">
      <origin xyz="0 0 0.10915" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.045" length="0.11"/></geometry>
    </collision>
  </link>

  <joint name="wrist_2_joint" type="revolute">
    <origin xyz="0 0 0.10915" rpy="1.5707963267948966 0 0"/>
    <parent link="wrist_1_link"/>
    <child link="wrist_2_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.2832" upper="6.2832" effort="28" velocity="3.2"/>
  </joint>
  <link name="wrist_2_link">
    <inertial><origin xyz="0 0 0.09465"/><mass value="1.219"/><inertia ixx="0.0021" ixy="0" ixz="0" iyy="0.0021" iyz="0" izz="0.0021"/></inertial>
    <visual name="wrist_3_housing">
      <origin xyz="0 0 0.09465" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.045" length="0.1"/></geometry>
      <material name="ur_grey"/>
    </visual>
    <collision name="wrist_3_housing">
      <origin xyz="0 0 0.09465" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.045" length="0.1"/></geometry>
    </collision>
  </link>

  <joint name="wrist_3_joint" type="revolute">
    <origin xyz="0 0 0.09465" rpy="-1.5707963267948966 0 0"/>
    <parent link="wrist_2_link"/>
    <child link="wrist_3_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.2832" upper="6.2832" effort="28" velocity="3.2"/>
  </joint>
  <link name="wrist_3_link">
    <inertial><origin xyz="0 0 0.066"/><mass value="0.1879"/><inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/></inertial>
    <visual name="flange_disc">
      <origin xyz="0 0 0.066"/>
      <geometry><cylinder radius="0.0375" length="0.033"/></geometry>
      <material name="ur_blue"/>
    </visual>
    <collision name="flange_disc">
      <origin xyz="0 0 0.066"/>
      <geometry><cylinder radius="0.0375" length="0.033"/></geometry>
    </collision>
  </link>

  <joint name="flange_joint" type="fixed">
    <origin xyz="0 0 0.0823" rpy="0 0 0"/>
    <parent link="wrist_3_link"/>
    <child link="flange"/>
  </joint>
  <link name="flange"/>
</robot>
