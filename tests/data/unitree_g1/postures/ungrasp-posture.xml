<?xml version="1.0"?>
<!-- The project's open-hand posture for the Unitree G1's Dex3 right hand (7 joints): fingers and
     thumb straight, the URDF's zero (the release task opens to it; mirrored for the left hand). -->
<posture name="ungrasp" chains="righthand">
  <joint name="right_hand_thumb_0_joint" position="0"/>
  <joint name="right_hand_thumb_1_joint" position="0"/>
  <joint name="right_hand_thumb_2_joint" position="0"/>
  <joint name="right_hand_middle_0_joint" position="0"/>
  <joint name="right_hand_middle_1_joint" position="0"/>
  <joint name="right_hand_index_0_joint" position="0"/>
  <joint name="right_hand_index_1_joint" position="0"/>
</posture>
