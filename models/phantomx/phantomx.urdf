<?xml version="1.0"?>
<!-- PhantomX Mark III-class hexapod, written for gaitgen from public dimensions (see ../README.md).
     Frames: x forward, y left, z up. Leg joints: coxa (yaw, +z), femur and tibia (pitch, axis -y so
     that a positive angle lifts the leg). At zero angles the coxa and femur point radially outward
     and horizontally, the tibia points straight down. Every link is a box (its inertia is the
     solid box's); feet are spheres on fixed joints. -->
<robot name="phantomx">
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.83"/>
      <inertia ixx="1.1067e-03" ixy="0" ixz="0" iyy="4.0947e-03" iyz="0" izz="4.9800e-03"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.24 0.12 0.04"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.24 0.12 0.04"/></geometry>
    </collision>
  </link>
  <link name="front_left_coxa">
    <inertial>
      <origin xyz="0.026 0 0" rpy="0 0 0"/>
      <mass value="0.07"/>
      <inertia ixx="1.2396e-05" ixy="0" ixz="0" iyy="2.2919e-05" iyz="0" izz="2.1023e-05"/>
    </inertial>
    <visual>
      <origin xyz="0.026 0 0" rpy="0 0 0"/>
      <geometry><box size="0.052 0.03 0.035"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.026 0 0" rpy="0 0 0"/>
      <geometry><box size="0.052 0.03 0.035"/></geometry>
    </collision>
  </link>
  <link name="front_left_femur">
    <inertial>
      <origin xyz="0.033 0 0" rpy="0 0 0"/>
      <mass value="0.075"/>
      <inertia ixx="1.3281e-05" ixy="0" ixz="0" iyy="3.4881e-05" iyz="0" izz="3.2850e-05"/>
    </inertial>
    <visual>
      <origin xyz="0.033 0 0" rpy="0 0 0"/>
      <geometry><box size="0.066 0.03 0.035"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.033 0 0" rpy="0 0 0"/>
      <geometry><box size="0.066 0.03 0.035"/></geometry>
    </collision>
  </link>
  <link name="front_left_tibia">
    <inertial>
      <origin xyz="0 0 -0.067" rpy="0 0 0"/>
      <mass value="0.035"/>
      <inertia ixx="5.3538e-05" ixy="0" ixz="0" iyy="5.3538e-05" iyz="0" izz="2.3333e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.067" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.134"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <geometry><box size="0.016 0.016 0.1"/></geometry>
    </collision>
  </link>
  <link name="front_left_foot">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="1.6200e-07" ixy="0" ixz="0" iyy="1.6200e-07" iyz="0" izz="1.6200e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.009"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.009"/></geometry>
    </collision>
  </link>
  <joint name="front_left_coxa_joint" type="revolute">
    <parent link="base_link"/>
    <child link="front_left_coxa"/>
    <origin xyz="0.12 0.06 0" rpy="0 0 0.7853981634"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.3" upper="1.3" effort="1.8" velocity="10.2"/>
  </joint>
  <joint name="front_left_femur_joint" type="revolute">
    <parent link="front_left_coxa"/>
    <child link="front_left_femur"/>
    <origin xyz="0.052 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-1.8" upper="1.8" effort="1.8" velocity="10.2"/>
  </joint>
  <joint name="front_left_tibia_joint" type="revolute">
    <parent link="front_left_femur"/>
    <child link="front_left_tibia"/>
    <origin xyz="0.066 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-1.8" upper="1.8" effort="1.8" velocity="10.2"/>
  </joint>
  <joint name="front_left_foot_joint" type="fixed">
    <parent link="front_left_tibia"/>
    <child link="front_left_foot"/>
    <origin xyz="0 0 -0.125" rpy="0 0 0"/>
  </joint>
  <link name="front_right_coxa">
    <inertial>
      <origin xyz="0.026 0 0" rpy="0 0 0"/>
      <mass value="0.07"/>
      <inertia ixx="1.2396e-05" ixy="0" ixz="0" iyy="2.2919e-05" iyz="0" izz="2.1023e-05"/>
    </inertial>
    <visual>
      <origin xyz="0.026 0 0" rpy="0 0 0"/>
      <geometry><box size="0.052 0.03 0.035"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.026 0 0" rpy="0 0 0"/>
      <geometry><box size="0.052 0.03 0.035"/></geometry>
    </collision>
  </link>
  <link name="front_right_femur">
    <inertial>
      <origin xyz="0.033 0 0" rpy="0 0 0"/>
      <mass value="0.075"/>
      <inertia ixx="1.3281e-05" ixy="0" ixz="0" iyy="3.4881e-05" iyz="0" izz="3.2850e-05"/>
    </inertial>
    <visual>
      <origin xyz="0.033 0 0" rpy="0 0 0"/>
      <geometry><box size="0.066 0.03 0.035"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.033 0 0" rpy="0 0 0"/>
      <geometry><box size="0.066 0.03 0.035"/></geometry>
    </collision>
  </link>
  <link name="front_right_tibia">
    <inertial>
      <origin xyz="0 0 -0.067" rpy="0 0 0"/>
      <mass value="0.035"/>
      <inertia ixx="5.3538e-05" ixy="0" ixz="0" iyy="5.3538e-05" iyz="0" izz="2.3333e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.067" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.134"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <geometry><box size="0.016 0.016 0.1"/></geometry>
    </collision>
  </link>
  <link name="front_right_foot">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="1.6200e-07" ixy="0" ixz="0" iyy="1.6200e-07" iyz="0" izz="1.6200e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.009"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.009"/></geometry>
    </collision>
  </link>
  <joint name="front_right_coxa_joint" type="revolute">
    <parent link="base_link"/>
    <child link="front_right_coxa"/>
    <origin xyz="0.12 -0.06 0" rpy="0 0 -0.7853981634"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.3" upper="1.3" effort="1.8" velocity="10.2"/>
  </joint>
  <joint name="front_right_femur_joint" type="revolute">
    <parent link="front_right_coxa"/>
    <child link="front_right_femur"/>
    <origin xyz="0.052 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-1.8" upper="1.8" effort="1.8" velocity="10.2"/>
  </joint>
  <joint name="front_right_tibia_joint" type="revolute">
    <parent link="front_right_femur"/>
    <child link="front_right_tibia"/>
    <origin xyz="0.066 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-1.8" upper="1.8" effort="1.8" velocity="10.2"/>
  </joint>
  <joint name="front_right_foot_joint" type="fixed">
    <parent link="front_right_tibia"/>
    <child link="front_right_foot"/>
    <origin xyz="0 0 -0.125" rpy="0 0 0"/>
  </joint>
  <link name="hind_left_coxa">
    <inertial>
      <origin xyz="0.026 0 0" rpy="0 0 0"/>
      <mass value="0.07"/>
      <inertia ixx="1.2396e-05" ixy="0" ixz="0" iyy="2.2919e-05" iyz="0" izz="2.1023e-05"/>
    </inertial>
    <visual>
      <origin xyz="0.026 0 0" rpy="0 0 0"/>
      <geometry><box size="0.052 0.03 0.035"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.026 0 0" rpy="0 0 0"/>
      <geometry><box size="0.052 0.03 0.035"/></geometry>
    </collision>
  </link>
  <link name="hind_left_femur">
    <inertial>
      <origin xyz="0.033 0 0" rpy="0 0 0"/>
      <mass value="0.075"/>
      <inertia ixx="1.3281e-05" ixy="0" ixz="0" iyy="3.4881e-05" iyz="0" izz="3.2850e-05"/>
    </inertial>
    <visual>
      <origin xyz="0.033 0 0" rpy="0 0 0"/>
      <geometry><box size="0.066 0.03 0.035"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.033 0 0" rpy="0 0 0"/>
      <geometry><box size="0.066 0.03 0.035"/></geometry>
    </collision>
  </link>
  <link name="hind_left_tibia">
    <inertial>
      <origin xyz="0 0 -0.067" rpy="0 0 0"/>
      <mass value="0.035"/>
      <inertia ixx="5.3538e-05" ixy="0" ixz="0" iyy="5.3538e-05" iyz="0" izz="2.3333e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.067" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.134"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <geometry><box size="0.016 0.016 0.1"/></geometry>
    </collision>
  </link>
  <link name="hind_left_foot">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="1.6200e-07" ixy="0" ixz="0" iyy="1.6200e-07" iyz="0" izz="1.6200e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.009"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.009"/></geometry>
    </collision>
  </link>
  <joint name="hind_left_coxa_joint" type="revolute">
    <parent link="base_link"/>
    <child link="hind_left_coxa"/>
    <origin xyz="-0.12 0.06 0" rpy="0 0 2.3561944902"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.3" upper="1.3" effort="1.8" velocity="10.2"/>
  </joint>
  <joint name="hind_left_femur_joint" type="revolute">
    <parent link="hind_left_coxa"/>
    <child link="hind_left_femur"/>
    <origin xyz="0.052 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-1.8" upper="1.8" effort="1.8" velocity="10.2"/>
  </joint>
  <joint name="hind_left_tibia_joint" type="revolute">
    <parent link="hind_left_femur"/>
    <child link="hind_left_tibia"/>
    <origin xyz="0.066 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-1.8" upper="1.8" effort="1.8" velocity="10.2"/>
  </joint>
  <joint name="hind_left_foot_joint" type="fixed">
    <parent link="hind_left_tibia"/>
    <child link="hind_left_foot"/>
    <origin xyz="0 0 -0.125" rpy="0 0 0"/>
  </joint>
  <link name="hind_right_coxa">
    <inertial>
      <origin xyz="0.026 0 0" rpy="0 0 0"/>
      <mass value="0.07"/>
      <inertia ixx="1.2396e-05" ixy="0" ixz="0" iyy="2.2919e-05" iyz="0" izz="2.1023e-05"/>
    </inertial>
    <visual>
      <origin xyz="0.026 0 0" rpy="0 0 0"/>
      <geometry><box size="0.052 0.03 0.035"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.026 0 0" rpy="0 0 0"/>
      <geometry><box size="0.052 0.03 0.035"/></geometry>
    </collision>
  </link>
  <link name="hind_right_femur">
    <inertial>
      <origin xyz="0.033 0 0" rpy="0 0 0"/>
      <mass value="0.075"/>
      <inertia ixx="1.3281e-05" ixy="0" ixz="0" iyy="3.4881e-05" iyz="0" izz="3.2850e-05"/>
    </inertial>
    <visual>
      <origin xyz="0.033 0 0" rpy="0 0 0"/>
      <geometry><box size="0.066 0.03 0.035"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.033 0 0" rpy="0 0 0"/>
      <geometry><box size="0.066 0.03 0.035"/></geometry>
    </collision>
  </link>
  <link name="hind_right_tibia">
    <inertial>
      <origin xyz="0 0 -0.067" rpy="0 0 0"/>
      <mass value="0.035"/>
      <inertia ixx="5.3538e-05" ixy="0" ixz="0" iyy="5.3538e-05" iyz="0" izz="2.3333e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.067" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.134"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <geometry><box size="0.016 0.016 0.1"/></geometry>
    </collision>
  </link>
  <link name="hind_right_foot">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="1.6200e-07" ixy="0" ixz="0" iyy="1.6200e-07" iyz="0" izz="1.6200e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.009"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.009"/></geometry>
    </collision>
  </link>
  <joint name="hind_right_coxa_joint" type="revolute">
    <parent link="base_link"/>
    <child link="hind_right_coxa"/>
    <origin xyz="-0.12 -0.06 0" rpy="0 0 -2.3561944902"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.3" upper="1.3" effort="1.8" velocity="10.2"/>
  </joint>
  <joint name="hind_right_femur_joint" type="revolute">
    <parent link="hind_right_coxa"/>
    <child link="hind_right_femur"/>
    <origin xyz="0.052 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-1.8" upper="1.8" effort="1.8" velocity="10.2"/>
  </joint>
  <joint name="hind_right_tibia_joint" type="revolute">
    <parent link="hind_right_femur"/>
    <child link="hind_right_tibia"/>
    <origin xyz="0.066 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-1.8" upper="1.8" effort="1.8" velocity="10.2"/>
  </joint>
  <joint name="hind_right_foot_joint" type="fixed">
    <parent link="hind_right_tibia"/>
    <child link="hind_right_foot"/>
    <origin xyz="0 0 -0.125" rpy="0 0 0"/>
  </joint>
  <link name="middle_left_coxa">
    <inertial>
      <origin xyz="0.026 0 0" rpy="0 0 0"/>
      <mass value="0.07"/>
      <inertia ixx="1.2396e-05" ixy="0" ixz="0" iyy="2.2919e-05" iyz="0" izz="2.1023e-05"/>
    </inertial>
    <visual>
      <origin xyz="0.026 0 0" rpy="0 0 0"/>
      <geometry><box size="0.052 0.03 0.035"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.026 0 0" rpy="0 0 0"/>
      <geometry><box size="0.052 0.03 0.035"/></geometry>
    </collision>
  </link>
  <link name="middle_left_femur">
    <inertial>
      <origin xyz="0.033 0 0" rpy="0 0 0"/>
      <mass value="0.075"/>
      <inertia ixx="1.3281e-05" ixy="0" ixz="0" iyy="3.4881e-05" iyz="0" izz="3.2850e-05"/>
    </inertial>
    <visual>
      <origin xyz="0.033 0 0" rpy="0 0 0"/>
      <geometry><box size="0.066 0.03 0.035"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.033 0 0" rpy="0 0 0"/>
      <geometry><box size="0.066 0.03 0.035"/></geometry>
    </collision>
  </link>
  <link name="middle_left_tibia">
    <inertial>
      <origin xyz="0 0 -0.067" rpy="0 0 0"/>
      <mass value="0.035"/>
      <inertia ixx="5.3538e-05" ixy="0" ixz="0" iyy="5.3538e-05" iyz="0" izz="2.3333e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.067" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.134"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <geometry><box size="0.016 0.016 0.1"/></geometry>
    </collision>
  </link>
  <link name="middle_left_foot">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="1.6200e-07" ixy="0" ixz="0" iyy="1.6200e-07" iyz="0" izz="1.6200e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.009"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.009"/></geometry>
    </collision>
  </link>
  <joint name="middle_left_coxa_joint" type="revolute">
    <parent link="base_link"/>
    <child link="middle_left_coxa"/>
    <origin xyz="0.0 0.1 0" rpy="0 0 1.5707963268"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.3" upper="1.3" effort="1.8" velocity="10.2"/>
  </joint>
  <joint name="middle_left_femur_joint" type="revolute">
    <parent link="middle_left_coxa"/>
    <child link="middle_left_femur"/>
    <origin xyz="0.052 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-1.8" upper="1.8" effort="1.8" velocity="10.2"/>
  </joint>
  <joint name="middle_left_tibia_joint" type="revolute">
    <parent link="middle_left_femur"/>
    <child link="middle_left_tibia"/>
    <origin xyz="0.066 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-1.8" upper="1.8" effort="1.8" velocity="10.2"/>
  </joint>
  <joint name="middle_left_foot_joint" type="fixed">
    <parent link="middle_left_tibia"/>
    <child link="middle_left_foot"/>
    <origin xyz="0 0 -0.125" rpy="0 0 0"/>
  </joint>
  <link name="middle_right_coxa">
    <inertial>
      <origin xyz="0.026 0 0" rpy="0 0 0"/>
      <mass value="0.07"/>
      <inertia ixx="1.2396e-05" ixy="0" ixz="0" iyy="2.2919e-05" iyz="0" izz="2.1023e-05"/>
    </inertial>
    <visual>
      <origin xyz="0.026 0 0" rpy="0 0 0"/>
      <geometry><box size="0.052 0.03 0.035"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.026 0 0" rpy="0 0 0"/>
      <geometry><box size="0.052 0.03 0.035"/></geometry>
    </collision>
  </link>
  <link name="middle_right_femur">
    <inertial>
      <origin xyz="0.033 0 0" rpy="0 0 0"/>
      <mass value="0.075"/>
      <inertia ixx="1.3281e-05" ixy="0" ixz="0" iyy="3.4881e-05" iyz="0" izz="3.2850e-05"/>
    </inertial>
    <visual>
      <origin xyz="0.033 0 0" rpy="0 0 0"/>
      <geometry><box size="0.066 0.03 0.035"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.033 0 0" rpy="0 0 0"/>
      <geometry><box size="0.066 0.03 0.035"/></geometry>
    </collision>
  </link>
  <link name="middle_right_tibia">
    <inertial>
      <origin xyz="0 0 -0.067" rpy="0 0 0"/>
      <mass value="0.035"/>
      <inertia ixx="5.3538e-05" ixy="0" ixz="0" iyy="5.3538e-05" iyz="0" izz="2.3333e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.067" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.134"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <geometry><box size="0.016 0.016 0.1"/></geometry>
    </collision>
  </link>
  <link name="middle_right_foot">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="1.6200e-07" ixy="0" ixz="0" iyy="1.6200e-07" iyz="0" izz="1.6200e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.009"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.009"/></geometry>
    </collision>
  </link>
  <joint name="middle_right_coxa_joint" type="revolute">
    <parent link="base_link"/>
    <child link="middle_right_coxa"/>
    <origin xyz="0.0 -0.1 0" rpy="0 0 -1.5707963268"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.3" upper="1.3" effort="1.8" velocity="10.2"/>
  </joint>
  <joint name="middle_right_femur_joint" type="revolute">
    <parent link="middle_right_coxa"/>
    <child link="middle_right_femur"/>
    <origin xyz="0.052 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-1.8" upper="1.8" effort="1.8" velocity="10.2"/>
  </joint>
  <joint name="middle_right_tibia_joint" type="revolute">
    <parent link="middle_right_femur"/>
    <child link="middle_right_tibia"/>
    <origin xyz="0.066 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-1.8" upper="1.8" effort="1.8" velocity="10.2"/>
  </joint>
  <joint name="middle_right_foot_joint" type="fixed">
    <parent link="middle_right_tibia"/>
    <child link="middle_right_foot"/>
    <origin xyz="0 0 -0.125" rpy="0 0 0"/>
  </joint>
</robot>
