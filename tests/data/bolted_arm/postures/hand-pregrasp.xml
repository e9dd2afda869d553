<?xml version="1.0"?>
<!-- The bolted arm's gripper open, ready to grasp. -->
<posture name="hand-pregrasp" chains="gripper">
  <joint name="finger_joint" position="0.035"/>
</posture>
