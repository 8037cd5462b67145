<?xml version="1.0"?>
<!-- A small arm for the URDF reader's tests and the MuJoCo comparison: a massless root link
     welded to the parent, a fixed flange, revolute joints about non-z axes, a continuous
     joint, rotated joint and inertial frames, off-diagonal inertia. -->
<robot name="arm">
  <material name="blue"><color rgba="0 0 1 1"/></material>
  <link name="base_link">
    <visual><origin xyz="0.1 0 0"/><geometry><box size="0.3 0.3 0.05"/></geometry></visual>
  </link>
  <link name="link1">
    <inertial>
      <origin xyz="0 0 0.25" rpy="0 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="0.05" ixy="0" ixz="0" iyy="0.05" iyz="0" izz="0.01"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.25" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.5"/></geometry>
      <material name="blue"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.25"/>
      <geometry><cylinder radius="0.05" length="0.5"/></geometry>
    </collision>
  </link>
  <link name="flange">
    <inertial>
      <origin xyz="0.1 0 0" rpy="0.3 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.002" ixy="0.0001" ixz="0" iyy="0.003" iyz="0.0002" izz="0.004"/>
    </inertial>
    <visual><geometry><box size="0.1 0.2 0.3"/></geometry>
      <material name="red"><color rgba="1 0 0 1"/></material></visual>
  </link>
  <link name="link2">
    <inertial>
      <origin xyz="0.2 0.01 0" rpy="0.1 0.2 0.3"/>
      <mass value="1.5"/>
      <inertia ixx="0.01" ixy="0.001" ixz="-0.002" iyy="0.04" iyz="0.0005" izz="0.035"/>
    </inertial>
    <visual><origin xyz="0.2 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><mesh filename="package://arm/meshes/link2.stl" scale="0.001 0.001 0.001"/></geometry></visual>
  </link>
  <link name="link3">
    <inertial>
      <origin xyz="0 0 0.05"/>
      <mass value="0.8"/>
      <inertia ixx="0.004" ixy="0" ixz="0" iyy="0.004" iyz="0" izz="0.002"/>
    </inertial>
    <collision><geometry><sphere radius="0.06"/></geometry></collision>
  </link>
  <joint name="shoulder" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0.1" rpy="0 0 0.5"/>
    <axis xyz="0 0 1"/>
    <dynamics damping="0.3" friction="0.1"/>
    <limit lower="-2.5" upper="2.5" effort="40" velocity="3"/>
  </joint>
  <joint name="flange_weld" type="fixed">
    <parent link="link1"/>
    <child link="flange"/>
    <origin xyz="0 0 0.5" rpy="0 0.4 0"/>
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="flange"/>
    <child link="link2"/>
    <origin xyz="0.05 0 0.02" rpy="0.2 -0.1 0.3"/>
    <axis xyz="0 1 1"/>
    <limit lower="-1" upper="1.5" effort="20" velocity="2"/>
    <safety_controller soft_lower_limit="-0.9" soft_upper_limit="1.4" k_position="10" k_velocity="1"/>
  </joint>
  <joint name="wrist" type="continuous">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.4 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit effort="5" velocity="4"/>
  </joint>
  <transmission name="t1"><type>transmission_interface/SimpleTransmission</type></transmission>
  <gazebo reference="link1"><material>Gazebo/Blue</material></gazebo>
</robot>
