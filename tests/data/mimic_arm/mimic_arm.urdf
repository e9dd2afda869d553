<?xml version="1.0"?>
<!-- The project's test robot for URDF mimic joints (issue 14): one arm on a torso, whose wrist
     joints follow the elbow (wrist_pitch = 0.5 elbow + 0.1; wrist_roll mimics wrist_pitch, so
     wrist_roll = elbow + 0.2 composed), and a two-finger gripper whose right finger mirrors the
     left (finger_right = -finger_left). The followers lie on the arm's path to its tip, so
     kinematics, Jacobians, planning and the commands must all couple them to their leaders. -->
<robot name="mimic_arm">
  <link name="torso">
    <inertial><origin xyz="0 0 0.3"/><mass value="10"/><inertia ixx="0.3" iyy="0.3" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0.3"/><geometry><box size="0.2 0.2 0.6"/></geometry></collision>
  </link>
  <link name="shoulder">
    <inertial><mass value="1"/><inertia ixx="0.002" iyy="0.002" izz="0.002" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="upper_arm">
    <inertial><origin xyz="0.15 0 0"/><mass value="1.5"/><inertia ixx="0.002" iyy="0.012" izz="0.012" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0.15 0 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.035" length="0.22"/></geometry></collision>
  </link>
  <link name="forearm">
    <inertial><origin xyz="0.12 0 0"/><mass value="1"/><inertia ixx="0.001" iyy="0.006" izz="0.006" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0.12 0 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.03" length="0.18"/></geometry></collision>
  </link>
  <link name="wrist">
    <inertial><mass value="0.2"/><inertia ixx="0.0002" iyy="0.0002" izz="0.0002" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="palm">
    <inertial><origin xyz="0.04 0 0"/><mass value="0.3"/><inertia ixx="0.0003" iyy="0.0003" izz="0.0003" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0.04 0 0"/><geometry><box size="0.06 0.08 0.03"/></geometry></collision>
  </link>
  <link name="finger_left">
    <inertial><mass value="0.05"/><inertia ixx="0.00001" iyy="0.00001" izz="0.00001" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0.03 0 0"/><geometry><box size="0.05 0.01 0.02"/></geometry></collision>
  </link>
  <link name="finger_right">
    <inertial><mass value="0.05"/><inertia ixx="0.00001" iyy="0.00001" izz="0.00001" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0.03 0 0"/><geometry><box size="0.05 0.01 0.02"/></geometry></collision>
  </link>

  <joint name="shoulder_pan" type="revolute">
    <parent link="torso"/><child link="shoulder"/><origin xyz="0 -0.15 0.55"/><axis xyz="0 0 1"/>
    <limit lower="-2.0" upper="2.0" effort="40" velocity="2.0"/>
  </joint>
  <joint name="shoulder_lift" type="revolute">
    <parent link="shoulder"/><child link="upper_arm"/><axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="40" velocity="2.0"/>
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="upper_arm"/><child link="forearm"/><origin xyz="0.3 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-0.2" upper="2.0" effort="30" velocity="2.0"/>
  </joint>
  <joint name="wrist_pitch" type="revolute">
    <parent link="forearm"/><child link="wrist"/><origin xyz="0.24 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="10" velocity="2.0"/>
    <mimic joint="elbow" multiplier="0.5" offset="0.1"/>
  </joint>
  <joint name="wrist_roll" type="revolute">
    <parent link="wrist"/><child link="palm"/><origin xyz="0.02 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-2.5" upper="2.5" effort="10" velocity="3.0"/>
    <mimic joint="wrist_pitch" multiplier="2"/>
  </joint>
  <joint name="finger_left_joint" type="prismatic">
    <parent link="palm"/><child link="finger_left"/><origin xyz="0.07 0.01 0"/><axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" effort="20" velocity="0.1"/>
  </joint>
  <joint name="finger_right_joint" type="prismatic">
    <parent link="palm"/><child link="finger_right"/><origin xyz="0.07 -0.01 0"/><axis xyz="0 1 0"/>
    <limit lower="-0.04" upper="0" effort="20" velocity="0.1"/>
    <mimic joint="finger_left_joint" multiplier="-1"/>
  </joint>
</robot>
