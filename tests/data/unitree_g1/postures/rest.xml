<?xml version="1.0"?>
<!-- The project's rest posture for the Unitree G1 (all 43 joints): the URDF's zero pose, standing
     straight, arms hanging with the forearms forward (the G1's elbow zero is bent 90 degrees),
     fingers straight. Needed by the arm tasks of robots/demos.matrix.xml (arm-to-rest takes its
     right-arm part) and as the start of the demos. -->
<posture name="rest" chains="leftleg rightleg torso leftarm rightarm lefthand righthand">
  <joint name="left_hip_pitch_joint" position="0"/>
  <joint name="left_hip_roll_joint" position="0"/>
  <joint name="left_hip_yaw_joint" position="0"/>
  <joint name="left_knee_joint" position="0"/>
  <joint name="left_ankle_pitch_joint" position="0"/>
  <joint name="left_ankle_roll_joint" position="0"/>
  <joint name="right_hip_pitch_joint" position="0"/>
  <joint name="right_hip_roll_joint" position="0"/>
  <joint name="right_hip_yaw_joint" position="0"/>
  <joint name="right_knee_joint" position="0"/>
  <joint name="right_ankle_pitch_joint" position="0"/>
  <joint name="right_ankle_roll_joint" position="0"/>
  <joint name="waist_yaw_joint" position="0"/>
  <joint name="waist_roll_joint" position="0"/>
  <joint name="waist_pitch_joint" position="0"/>
  <joint name="left_shoulder_pitch_joint" position="0"/>
  <joint name="left_shoulder_roll_joint" position="0"/>
  <joint name="left_shoulder_yaw_joint" position="0"/>
  <joint name="left_elbow_joint" position="0"/>
  <joint name="left_wrist_roll_joint" position="0"/>
  <joint name="left_wrist_pitch_joint" position="0"/>
  <joint name="left_wrist_yaw_joint" position="0"/>
  <joint name="left_hand_thumb_0_joint" position="0"/>
  <joint name="left_hand_thumb_1_joint" position="0"/>
  <joint name="left_hand_thumb_2_joint" position="0"/>
  <joint name="left_hand_middle_0_joint" position="0"/>
  <joint name="left_hand_middle_1_joint" position="0"/>
  <joint name="left_hand_index_0_joint" position="0"/>
  <joint name="left_hand_index_1_joint" position="0"/>
  <joint name="right_shoulder_pitch_joint" position="0"/>
  <joint name="right_shoulder_roll_joint" position="0"/>
  <joint name="right_shoulder_yaw_joint" position="0"/>
  <joint name="right_elbow_joint" position="0"/>
  <joint name="right_wrist_roll_joint" position="0"/>
  <joint name="right_wrist_pitch_joint" position="0"/>
  <joint name="right_wrist_yaw_joint" position="0"/>
  <joint name="right_hand_thumb_0_joint" position="0"/>
  <joint name="right_hand_thumb_1_joint" position="0"/>
  <joint name="right_hand_thumb_2_joint" position="0"/>
  <joint name="right_hand_middle_0_joint" position="0"/>
  <joint name="right_hand_middle_1_joint" position="0"/>
  <joint name="right_hand_index_0_joint" position="0"/>
  <joint name="right_hand_index_1_joint" position="0"/>
</posture>
