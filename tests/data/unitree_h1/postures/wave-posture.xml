<?xml version="1.0"?>
<!-- The project's wave-ready posture for the Unitree H1 (its right arm: 4 joints, no wrist). -->
<posture name="wave-ready" chains="rightarm">
  <joint name="right_shoulder_pitch_joint" position="0"/>
  <joint name="right_shoulder_roll_joint" position="-1.2"/>
  <joint name="right_shoulder_yaw_joint" position="0"/>
  <joint name="right_elbow_joint" position="1.2"/>
</posture>
