<?xml version="1.0"?>
<!-- The bolted arm's open gripper (the release task opens to it). -->
<posture name="ungrasp" chains="gripper">
  <joint name="finger_joint" position="0.035"/>
</posture>
