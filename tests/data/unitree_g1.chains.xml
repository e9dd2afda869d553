<?xml version="1.0"?>
<!-- The project's chain map for the Unitree G1 with Dex3 hands
     (../shared/robots/unitree_g1/g1_29dof_with_hand_rev_1_0.urdf, as published: not ours and never
     copied here). 43 joints: legs 6+6, waist 3, arms 7+7, hands 7+7. The head is fixed to the torso:
     the head chain is absent, which the library reports as an absent chain, not an error. The file's
     floating root joint is commented out as published, so its root link, the pelvis, is the base. -->
<chain-map robot="g1">
  <!-- Standing straight, the pelvis origin is about 0.787 m up: hip 0.1027 + 0.0305 + 0.1241,
       thigh 0.1773, shin 0.3000, ankle 0.0176, sole 0.035 (the foot's contact spheres). -->
  <base root-link="pelvis" height="0.787" max-linear-velocity="1.0" max-angular-velocity="1.0"/>
  <acceleration-limits default="10.0"/>
  <chain name="leftleg" side="left" tip-link="left_ankle_roll_link"
         joints="left_hip_pitch_joint left_hip_roll_joint left_hip_yaw_joint left_knee_joint left_ankle_pitch_joint left_ankle_roll_joint"/>
  <chain name="rightleg" side="right" tip-link="right_ankle_roll_link"
         joints="right_hip_pitch_joint right_hip_roll_joint right_hip_yaw_joint right_knee_joint right_ankle_pitch_joint right_ankle_roll_joint"/>
  <chain name="torso" joints="waist_yaw_joint waist_roll_joint waist_pitch_joint" tip-link="torso_link"/>
  <chain name="leftarm" side="left" tip-link="left_wrist_yaw_link"
         joints="left_shoulder_pitch_joint left_shoulder_roll_joint left_shoulder_yaw_joint left_elbow_joint left_wrist_roll_joint left_wrist_pitch_joint left_wrist_yaw_joint"/>
  <chain name="rightarm" side="right" tip-link="right_wrist_yaw_link"
         joints="right_shoulder_pitch_joint right_shoulder_roll_joint right_shoulder_yaw_joint right_elbow_joint right_wrist_roll_joint right_wrist_pitch_joint right_wrist_yaw_joint"/>
  <chain name="lefthand" side="left" tip-link="left_hand_palm_link"
         joints="left_hand_thumb_0_joint left_hand_thumb_1_joint left_hand_thumb_2_joint left_hand_middle_0_joint left_hand_middle_1_joint left_hand_index_0_joint left_hand_index_1_joint"/>
  <chain name="righthand" side="right" tip-link="right_hand_palm_link"
         joints="right_hand_thumb_0_joint right_hand_thumb_1_joint right_hand_thumb_2_joint right_hand_middle_0_joint right_hand_middle_1_joint right_hand_index_0_joint right_hand_index_1_joint"/>
  <!-- The Dex3 hands close along a line from open (the URDF's zero: thumb and fingers straight) to
       closed (fingers curled towards the palm's +y for the right hand, the thumb towards +x),
       each joint in the chain's order; the left hand's the mirror image (mirror signs below). -->
  <hand chain="righthand" palm-link="right_hand_palm_link" open="0 0 0 0 0 0 0" closed="0 -0.9 -1.5 1.4 1.6 1.4 1.6"/>
  <hand chain="lefthand" palm-link="left_hand_palm_link" open="0 0 0 0 0 0 0" closed="0 0.9 1.5 -1.4 -1.6 -1.4 -1.6"/>
  <chain name="base" base="true"/>
  <abstract name="singlearm" of="rightarm leftarm"/>
  <abstract name="singlehand" of="righthand lefthand"/>
  <abstract name="singleleg" of="rightleg leftleg"/>
  <!-- The G1's left and right frames are mirror images (the shoulder frames rolled by +-0.279, the
       y offsets of every origin opposite), so joints about y (pitch) keep their sign and joints about
       x (roll) or z (yaw) flip it: the URDF's limits agree (left hip roll -0.52..2.97, right
       -2.97..0.52; left middle finger -1.57..0, right 0..1.57). -->
  <mirror right="right_hip_pitch_joint" left="left_hip_pitch_joint" sign="1"/>
  <mirror right="right_hip_roll_joint" left="left_hip_roll_joint" sign="-1"/>
  <mirror right="right_hip_yaw_joint" left="left_hip_yaw_joint" sign="-1"/>
  <mirror right="right_knee_joint" left="left_knee_joint" sign="1"/>
  <mirror right="right_ankle_pitch_joint" left="left_ankle_pitch_joint" sign="1"/>
  <mirror right="right_ankle_roll_joint" left="left_ankle_roll_joint" sign="-1"/>
  <mirror right="right_shoulder_pitch_joint" left="left_shoulder_pitch_joint" sign="1"/>
  <mirror right="right_shoulder_roll_joint" left="left_shoulder_roll_joint" sign="-1"/>
  <mirror right="right_shoulder_yaw_joint" left="left_shoulder_yaw_joint" sign="-1"/>
  <mirror right="right_elbow_joint" left="left_elbow_joint" sign="1"/>
  <mirror right="right_wrist_roll_joint" left="left_wrist_roll_joint" sign="-1"/>
  <mirror right="right_wrist_pitch_joint" left="left_wrist_pitch_joint" sign="1"/>
  <mirror right="right_wrist_yaw_joint" left="left_wrist_yaw_joint" sign="-1"/>
  <mirror right="right_hand_thumb_0_joint" left="left_hand_thumb_0_joint" sign="1"/>
  <mirror right="right_hand_thumb_1_joint" left="left_hand_thumb_1_joint" sign="-1"/>
  <mirror right="right_hand_thumb_2_joint" left="left_hand_thumb_2_joint" sign="-1"/>
  <mirror right="right_hand_middle_0_joint" left="left_hand_middle_0_joint" sign="-1"/>
  <mirror right="right_hand_middle_1_joint" left="left_hand_middle_1_joint" sign="-1"/>
  <mirror right="right_hand_index_0_joint" left="left_hand_index_0_joint" sign="-1"/>
  <mirror right="right_hand_index_1_joint" left="left_hand_index_1_joint" sign="-1"/>
</chain-map>
