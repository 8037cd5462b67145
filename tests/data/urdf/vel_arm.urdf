<?xml version="1.0"?>
<!-- One link on a revolute joint with a small velocity limit, for the run's velocity report. -->
<robot name="velarm">
  <link name="base_link"/>
  <link name="link1">
    <inertial>
      <origin xyz="0.25 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.05" iyz="0" izz="0.05"/>
    </inertial>
  </link>
  <joint name="elbow" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="10" velocity="0.5"/>
  </joint>
</robot>
