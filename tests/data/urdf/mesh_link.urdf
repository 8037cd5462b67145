<?xml version="1.0"?>
<!-- One link with mesh shapes, for the MJCF export's test: a visual mesh whose file exists
     beside this file (meshes/tet.stl, a binary STL tetrahedron), scaled, and a collision mesh
     whose file does not. -->
<robot name="mesh_link">
  <link name="base"/>
  <link name="paddle">
    <inertial>
      <origin xyz="0 0 0.1"/>
      <mass value="1.0"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.005"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.05" rpy="0 0 0.5"/>
      <geometry><mesh filename="meshes/tet.stl" scale="2 2 2"/></geometry>
      <material name="grey"><color rgba="0.5 0.5 0.5 1"/></material>
    </visual>
    <collision>
      <geometry><mesh filename="meshes/missing.stl"/></geometry>
    </collision>
  </link>
  <joint name="hinge" type="revolute">
    <parent link="base"/>
    <child link="paddle"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/>
  </joint>
</robot>
