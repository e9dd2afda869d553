<?xml version="1.0"?>
<posture name="rest" chains="arm gripper">
  <joint name="shoulder_pan" position="0"/>
  <joint name="shoulder_lift" position="0.4"/>
  <joint name="elbow" position="1.2"/>
  <joint name="wrist_roll" position="0"/>
  <joint name="wrist_pitch" position="0.8"/>
  <joint name="wrist_yaw" position="0"/>
  <joint name="finger_joint" position="0.02"/>
</posture>
