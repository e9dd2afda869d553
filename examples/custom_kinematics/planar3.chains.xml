<?xml version="1.0"?>
<!-- The chain map of the planar arm (examples/custom_kinematics): one arm, no hand, no legs. -->
<chain-map robot="planar3" urdf="planar3.urdf">
  <base root-link="base_link" height="0.0" max-linear-velocity="0.5" max-angular-velocity="1.0"/>
  <acceleration-limits default="4.0"/>
  <chain name="arm" role="rightarm" side="right" joints="joint1 joint2 joint3" tip-link="tool"/>
  <abstract name="singlearm" of="arm"/>
</chain-map>
