<?xml version="1.0"?>
<!-- A bow for a legless robot: the camera head pitches down and both arms come forward, hold, back. -->
<trajectory-set name="bow" interpolation="quintic" boundary="rest">
  <joint-trajectory chains="neck" joints="neck_yaw neck_pitch">
    <waypoint time="0.0" positions="0 0"/>
    <waypoint time="1.0" positions="0 0.5"/>
    <waypoint time="2.0" positions="0 0.5"/>
    <waypoint time="3.0" positions="0 0"/>
  </joint-trajectory>
  <joint-trajectory chains="arm_r arm_l"
      joints="arm_r_j1 arm_r_j4 arm_l_j1 arm_l_j4">
    <waypoint time="0.0" positions="0 -0.15 0 -0.15"/>
    <waypoint time="1.0" positions="-0.3 -0.3 -0.3 -0.3"/>
    <waypoint time="2.0" positions="-0.3 -0.3 -0.3 -0.3"/>
    <waypoint time="3.0" positions="0 -0.15 0 -0.15"/>
  </joint-trajectory>
</trajectory-set>
