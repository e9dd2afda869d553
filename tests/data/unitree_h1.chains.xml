<?xml version="1.0"?>
<!-- The project's chain map for the Unitree H1 (../shared/robots/unitree_h1/h1.urdf, not ours and
     never copied here). H1 has no hands, no wrists and no neck: head, lefthand, righthand and
     singlehand are absent, which the library reports as absent chains, not errors. -->
<chain-map robot="h1">
  <!-- Standing, the pelvis origin is about 1.03 m up: hip offset 0.174, thigh 0.4, shin 0.4, ankle. -->
  <base root-link="pelvis" height="1.03" max-linear-velocity="1.0" max-angular-velocity="1.0"/>
  <acceleration-limits default="10.0"/>
  <chain name="leftleg" side="left" tip-link="left_ankle_link"
         joints="left_hip_yaw_joint left_hip_roll_joint left_hip_pitch_joint left_knee_joint left_ankle_joint"/>
  <chain name="rightleg" side="right" tip-link="right_ankle_link"
         joints="right_hip_yaw_joint right_hip_roll_joint right_hip_pitch_joint right_knee_joint right_ankle_joint"/>
  <chain name="torso" joints="torso_joint" tip-link="torso_link"/>
  <chain name="leftarm" side="left" tip-link="left_elbow_link"
         joints="left_shoulder_pitch_joint left_shoulder_roll_joint left_shoulder_yaw_joint left_elbow_joint"/>
  <chain name="rightarm" side="right" tip-link="right_elbow_link"
         joints="right_shoulder_pitch_joint right_shoulder_roll_joint right_shoulder_yaw_joint right_elbow_joint"/>
  <chain name="base" base="true"/>
  <abstract name="singlearm" of="rightarm leftarm"/>
  <abstract name="singleleg" of="rightleg leftleg"/>
  <!-- The H1's left and right frames are mirror images (shoulder frames rolled by +-0.436), so
       pitch axes (y) keep their sign and roll (x) and yaw (z) axes flip it. -->
  <mirror right="right_hip_yaw_joint" left="left_hip_yaw_joint" sign="-1"/>
  <mirror right="right_hip_roll_joint" left="left_hip_roll_joint" sign="-1"/>
  <mirror right="right_hip_pitch_joint" left="left_hip_pitch_joint" sign="1"/>
  <mirror right="right_knee_joint" left="left_knee_joint" sign="1"/>
  <mirror right="right_ankle_joint" left="left_ankle_joint" sign="1"/>
  <mirror right="right_shoulder_pitch_joint" left="left_shoulder_pitch_joint" sign="1"/>
  <mirror right="right_shoulder_roll_joint" left="left_shoulder_roll_joint" sign="-1"/>
  <mirror right="right_shoulder_yaw_joint" left="left_shoulder_yaw_joint" sign="-1"/>
  <mirror right="right_elbow_joint" left="left_elbow_joint" sign="1"/>
</chain-map>
