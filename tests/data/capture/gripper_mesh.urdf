<?xml version="1.0"?>
<!-- The gripper with a mesh as its palm's collision shape (refused by the capture). -->
<robot name="gripper">
  <link name="mount"/>
  <link name="palm">
    <inertial>
      <mass value="2"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.01"/>
    </inertial>
    <collision>
      <geometry><mesh filename="package://gripper/meshes/palm.stl"/></geometry>
    </collision>
  </link>
  <joint name="wrist" type="revolute">
    <parent link="mount"/>
    <child link="palm"/>
    <axis xyz="0 0 1"/>
  </joint>
</robot>
