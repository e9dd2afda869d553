<?xml version="1.0"?>
<!-- The chain map of the mimic-joint test robot: the followers (wrist_pitch, wrist_roll,
     finger_right_joint) are in no chain; their leaders move them. -->
<chain-map robot="mimic_arm" urdf="mimic_arm.urdf">
  <base root-link="torso" height="0.8" max-linear-velocity="0.5" max-angular-velocity="1.0"/>
  <acceleration-limits default="8.0"/>
  <chain name="rightarm" side="right" tip-link="palm" joints="shoulder_pan shoulder_lift elbow"/>
  <chain name="righthand" side="right" tip-link="finger_left" joints="finger_left_joint"/>
  <chain name="base" base="true"/>
  <abstract name="singlearm" of="rightarm"/>
  <abstract name="singlehand" of="righthand"/>
</chain-map>
