<?xml version="1.0"?>
<!-- The bolted arm's wave-ready posture: the upper arm up, the forearm tilted forward, the wrist
     straight. -->
<posture name="wave-ready" chains="arm">
  <joint name="shoulder_pan" position="0"/>
  <joint name="shoulder_lift" position="0"/>
  <joint name="elbow" position="0.5"/>
  <joint name="wrist_roll" position="0"/>
  <joint name="wrist_pitch" position="0"/>
  <joint name="wrist_yaw" position="0"/>
</posture>
