<?xml version="1.0"?>
<!-- A planar three-link arm on a pedestal (a SCARA-like arm: its links stacked 5 cm apart so
     they pass over each other), for examples/custom_kinematics. Written by hand. -->
<robot name="planar3">
  <link name="base_link">
    <inertial><origin xyz="0 0 0.25"/><mass value="10"/><inertia ixx="0.3" ixy="0" ixz="0" iyy="0.3" iyz="0" izz="0.05"/></inertial>
    <visual><origin xyz="0 0 0.25"/><geometry><cylinder radius="0.08" length="0.5"/></geometry></visual>
    <collision><origin xyz="0 0 0.25"/><geometry><cylinder radius="0.08" length="0.5"/></geometry></collision>
  </link>
  <joint name="joint1" type="revolute">
    <parent link="base_link"/><child link="link1"/>
    <origin xyz="0.0 0 0.5" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.6" upper="2.6" velocity="1.5" effort="40"/>
  </joint>
  <link name="link1">
    <inertial><origin xyz="0.2 0 0"/><mass value="2.0"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/></inertial>
    <visual><origin xyz="0.2 0 0"/><geometry><box size="0.4 0.05 0.03"/></geometry></visual>
    <collision><origin xyz="0.2 0 0"/><geometry><box size="0.36 0.05 0.03"/></geometry></collision>
  </link>
  <joint name="joint2" type="revolute">
    <parent link="link1"/><child link="link2"/>
    <origin xyz="0.4 0 0.05" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.6" upper="2.6" velocity="1.5" effort="40"/>
  </joint>
  <link name="link2">
    <inertial><origin xyz="0.15 0 0"/><mass value="1.5"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/></inertial>
    <visual><origin xyz="0.15 0 0"/><geometry><box size="0.3 0.05 0.03"/></geometry></visual>
    <collision><origin xyz="0.15 0 0"/><geometry><box size="0.26 0.05 0.03"/></geometry></collision>
  </link>
  <joint name="joint3" type="revolute">
    <parent link="link2"/><child link="link3"/>
    <origin xyz="0.3 0 0.05" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.6" upper="2.6" velocity="1.5" effort="40"/>
  </joint>
  <link name="link3">
    <inertial><origin xyz="0.1 0 0"/><mass value="1.0"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/></inertial>
    <visual><origin xyz="0.1 0 0"/><geometry><box size="0.2 0.05 0.03"/></geometry></visual>
    <collision><origin xyz="0.1 0 0"/><geometry><box size="0.16 0.05 0.03"/></geometry></collision>
  </link>
  <joint name="tool_mount" type="fixed">
    <parent link="link3"/><child link="tool"/>
    <origin xyz="0.2 0 0" rpy="0 0 0"/>
  </joint>
  <link name="tool"/>
</robot>
