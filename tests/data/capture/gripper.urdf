<?xml version="1.0"?>
<!-- A one-joint gripper for the capture's test of shapes taken from the model: the palm's
     collision box and (rolled) cylinder, and the fingertip sphere of a link welded to it. -->
<robot name="gripper">
  <link name="mount"/>
  <link name="palm">
    <inertial>
      <origin xyz="0 0 0.1"/>
      <mass value="2"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.01"/>
    </inertial>
    <visual><geometry><box size="0.2 0.2 0.05"/></geometry></visual>
    <collision>
      <origin xyz="0 0 0.025"/>
      <geometry><box size="0.2 0.2 0.05"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0.125" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.02" length="0.25"/></geometry>
    </collision>
  </link>
  <link name="finger">
    <inertial>
      <mass value="0.5"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.0005"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.0625"/>
      <geometry><sphere radius="0.03"/></geometry>
    </collision>
  </link>
  <joint name="wrist" type="revolute">
    <parent link="mount"/>
    <child link="palm"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="finger_weld" type="fixed">
    <parent link="palm"/>
    <child link="finger"/>
    <origin xyz="0 0 0.25"/>
  </joint>
</robot>
