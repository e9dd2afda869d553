<?xml version="1.0"?>
<!-- The chain map of the fixed-base test robot: no base chain, so it has no mobile base. <base>
     still says where its root stands (on the floor) and has no velocity limits. -->
<chain-map robot="bolted_arm" urdf="bolted_arm.urdf">
  <base root-link="world" height="0"/>
  <acceleration-limits default="8.0"/>
  <chain name="arm" role="rightarm" side="right" tip-link="palm"
         joints="shoulder_pan shoulder_lift elbow wrist_roll wrist_pitch wrist_yaw"/>
  <chain name="gripper" role="righthand" side="right" tip-link="finger_a" joints="finger_joint"/>
  <abstract name="singlearm" of="arm"/>
  <abstract name="singlehand" of="gripper"/>
</chain-map>
