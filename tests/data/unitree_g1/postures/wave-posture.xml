<?xml version="1.0"?>
<!-- The project's wave-ready posture for the Unitree G1 (its right arm, 7 joints): the upper arm
     raised sideways (shoulder roll -1.2, outward on the right), forearm forward, wrist straight. -->
<posture name="wave-ready" chains="rightarm">
  <joint name="right_shoulder_pitch_joint" position="0"/>
  <joint name="right_shoulder_roll_joint" position="-1.2"/>
  <joint name="right_shoulder_yaw_joint" position="0"/>
  <joint name="right_elbow_joint" position="0"/>
  <joint name="right_wrist_roll_joint" position="0"/>
  <joint name="right_wrist_pitch_joint" position="0"/>
  <joint name="right_wrist_yaw_joint" position="0"/>
</posture>
