<?xml version="1.0"?>
<posture name="rest" chains="rightarm righthand">
  <joint name="shoulder_pan" position="0"/>
  <joint name="shoulder_lift" position="0.3"/>
  <joint name="elbow" position="0.6"/>
  <joint name="finger_left_joint" position="0.02"/>
</posture>
