<?xml version="1.0"?>
<!-- A box with a two-link arm: revolute, then continuous, then a fixed tip. The second link's
     inertial frame is offset and rotated and its tensor is not diagonal, to exercise the
     principal-axes path of the multibody builder. -->
<robot name="pendulum">
  <link name="base">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/>
    </inertial>
    <collision><geometry><box size="0.2 0.2 0.2"/></geometry></collision>
  </link>
  <link name="upper">
    <inertial>
      <origin xyz="0 0 -0.1" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.0001"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.1" rpy="0 0 0"/>
      <geometry><cylinder radius="0.01" length="0.2"/></geometry>
    </collision>
  </link>
  <link name="lower">
    <inertial>
      <origin xyz="0.01 0.02 -0.08" rpy="0.3 -0.2 0.5"/>
      <mass value="0.2"/>
      <inertia ixx="0.0008" ixy="0.0001" ixz="0.00005" iyy="0.0007" iyz="-0.00002" izz="0.0004"/>
    </inertial>
  </link>
  <link name="tip">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="0.00001" ixy="0" ixz="0" iyy="0.00001" iyz="0" izz="0.00001"/>
    </inertial>
    <collision><geometry><sphere radius="0.02"/></geometry></collision>
  </link>
  <joint name="shoulder" type="revolute">
    <parent link="base"/>
    <child link="upper"/>
    <origin xyz="0.1 0 0" rpy="0 0 0.4"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="5" velocity="5"/>
  </joint>
  <joint name="elbow" type="continuous">
    <parent link="upper"/>
    <child link="lower"/>
    <origin xyz="0 0 -0.2" rpy="0.2 0 0"/>
    <axis xyz="1 0 1"/>
  </joint>
  <joint name="tip_joint" type="fixed">
    <parent link="lower"/>
    <child link="tip"/>
    <origin xyz="0 0 -0.16" rpy="0 0.1 0"/>
  </joint>
</robot>
