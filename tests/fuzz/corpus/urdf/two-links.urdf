<?xml version="1.0"?>
<robot name="two">
  <link name="base"><inertial><mass value="1"/><origin xyz="0 0 0.1" rpy="0 0 0"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>
    <collision><geometry><box size="0.1 0.2 0.3"/></geometry></collision></link>
  <link name="arm"><collision><origin xyz="0 0 0.2" rpy="0 1.57 0"/><geometry><cylinder radius="0.05" length="0.4"/></geometry></collision>
    <collision><geometry><sphere radius="0.1"/></geometry></collision></link>
  <link name="tool"><visual><geometry><mesh filename="tool.stl" scale="1 1 1"/></geometry></visual><collision><geometry><mesh filename="tool.stl"/></geometry></collision></link>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="arm"/><origin xyz="0 0 0.3" rpy="0 0 0"/>
    <axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="10" velocity="2"/></joint>
  <joint name="wrist" type="continuous"><parent link="arm"/><child link="tool"/><axis xyz="0 0 1"/><limit effort="1" velocity="3"/></joint>
</robot>
