<?xml version="1.0"?>
<!-- The bolted arm's gripper nearly closed. -->
<posture name="grasp" chains="gripper">
  <joint name="finger_joint" position="0.005"/>
</posture>
