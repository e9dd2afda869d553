<?xml version="1.0"?>
<!-- The project's rest posture for the Unitree H1 (all 19 joints): standing straight, arms hanging
     with the elbows bent 0.3 rad forward (positive elbow flexion; the wave-ready posture bends it
     1.2). Needed by the arm tasks of robots/demos.matrix.xml (arm-to-rest takes its right-arm part)
     and as the start of the demos. -->
<posture name="rest" chains="leftleg rightleg torso leftarm rightarm">
  <joint name="left_hip_yaw_joint" position="0"/>
  <joint name="left_hip_roll_joint" position="0"/>
  <joint name="left_hip_pitch_joint" position="0"/>
  <joint name="left_knee_joint" position="0"/>
  <joint name="left_ankle_joint" position="0"/>
  <joint name="right_hip_yaw_joint" position="0"/>
  <joint name="right_hip_roll_joint" position="0"/>
  <joint name="right_hip_pitch_joint" position="0"/>
  <joint name="right_knee_joint" position="0"/>
  <joint name="right_ankle_joint" position="0"/>
  <joint name="torso_joint" position="0"/>
  <joint name="left_shoulder_pitch_joint" position="0"/>
  <joint name="left_shoulder_roll_joint" position="0"/>
  <joint name="left_shoulder_yaw_joint" position="0"/>
  <joint name="left_elbow_joint" position="0.3"/>
  <joint name="right_shoulder_pitch_joint" position="0"/>
  <joint name="right_shoulder_roll_joint" position="0"/>
  <joint name="right_shoulder_yaw_joint" position="0"/>
  <joint name="right_elbow_joint" position="0.3"/>
</posture>
