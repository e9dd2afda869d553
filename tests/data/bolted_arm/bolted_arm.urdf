<?xml version="1.0"?>
<!-- The project's test robot for a fixed base (issue 14): a six-joint arm with a one-joint
     gripper, bolted to the floor the way published arm URDFs say it, an empty `world` link joined
     to the robot by a fixed joint. It has no mobile base: tasks that could walk closer (reach)
     work with the arm alone, and tasks that only work by turning the base (facing) are not
     applicable. The arm stands up at zero; it reaches about 0.85 m from its shoulder (0.5 m up). -->
<robot name="bolted_arm">
  <link name="world"/>
  <link name="pedestal">
    <inertial><origin xyz="0 0 0.2"/><mass value="20"/><inertia ixx="0.3" iyy="0.3" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0.2"/><geometry><cylinder radius="0.09" length="0.4"/></geometry></collision>
  </link>
  <link name="turret">
    <inertial><origin xyz="0 0 0.05"/><mass value="2"/><inertia ixx="0.004" iyy="0.004" izz="0.004" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0.04"/><geometry><cylinder radius="0.07" length="0.06"/></geometry></collision>
  </link>
  <link name="upper_arm">
    <inertial><origin xyz="0 0 0.17"/><mass value="2"/><inertia ixx="0.02" iyy="0.02" izz="0.002" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0.175"/><geometry><cylinder radius="0.04" length="0.27"/></geometry></collision>
  </link>
  <link name="forearm">
    <inertial><origin xyz="0 0 0.15"/><mass value="1.2"/><inertia ixx="0.01" iyy="0.01" izz="0.001" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0.15"/><geometry><cylinder radius="0.035" length="0.22"/></geometry></collision>
  </link>
  <link name="wrist_1">
    <inertial><mass value="0.3"/><inertia ixx="0.0003" iyy="0.0003" izz="0.0003" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="wrist_2">
    <inertial><origin xyz="0 0 0.03"/><mass value="0.3"/><inertia ixx="0.0003" iyy="0.0003" izz="0.0003" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0.03"/><geometry><cylinder radius="0.03" length="0.04"/></geometry></collision>
  </link>
  <link name="palm">
    <inertial><origin xyz="0 0 0.03"/><mass value="0.3"/><inertia ixx="0.0003" iyy="0.0003" izz="0.0003" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0.02"/><geometry><box size="0.08 0.06 0.03"/></geometry></collision>
  </link>
  <link name="finger_a">
    <inertial><mass value="0.05"/><inertia ixx="0.00001" iyy="0.00001" izz="0.00001" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0.025"/><geometry><box size="0.01 0.02 0.05"/></geometry></collision>
  </link>
  <link name="finger_b">
    <inertial><mass value="0.05"/><inertia ixx="0.00001" iyy="0.00001" izz="0.00001" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0.025"/><geometry><box size="0.01 0.02 0.05"/></geometry></collision>
  </link>

  <joint name="bolts" type="fixed">
    <parent link="world"/><child link="pedestal"/>
  </joint>
  <joint name="shoulder_pan" type="revolute">
    <parent link="pedestal"/><child link="turret"/><origin xyz="0 0 0.4"/><axis xyz="0 0 1"/>
    <limit lower="-3.0" upper="3.0" effort="80" velocity="2.0"/>
  </joint>
  <joint name="shoulder_lift" type="revolute">
    <parent link="turret"/><child link="upper_arm"/><origin xyz="0 0 0.1"/><axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="2.0" effort="80" velocity="2.0"/>
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="upper_arm"/><child link="forearm"/><origin xyz="0 0 0.35"/><axis xyz="0 1 0"/>
    <limit lower="-2.6" upper="2.6" effort="50" velocity="2.0"/>
  </joint>
  <joint name="wrist_roll" type="revolute">
    <parent link="forearm"/><child link="wrist_1"/><origin xyz="0 0 0.3"/><axis xyz="0 0 1"/>
    <limit lower="-3.0" upper="3.0" effort="10" velocity="3.0"/>
  </joint>
  <joint name="wrist_pitch" type="revolute">
    <parent link="wrist_1"/><child link="wrist_2"/><axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="2.0" effort="10" velocity="3.0"/>
  </joint>
  <joint name="wrist_yaw" type="revolute">
    <parent link="wrist_2"/><child link="palm"/><origin xyz="0 0 0.06"/><axis xyz="0 0 1"/>
    <limit lower="-3.0" upper="3.0" effort="10" velocity="3.0"/>
  </joint>
  <joint name="finger_joint" type="prismatic">
    <parent link="palm"/><child link="finger_a"/><origin xyz="0 0.012 0.035"/><axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" effort="20" velocity="0.1"/>
  </joint>
  <joint name="finger_mimic_joint" type="prismatic">
    <parent link="palm"/><child link="finger_b"/><origin xyz="0 -0.012 0.035"/><axis xyz="0 1 0"/>
    <limit lower="-0.04" upper="0" effort="20" velocity="0.1"/>
    <mimic joint="finger_joint" multiplier="-1"/>
  </joint>
</robot>
