<?xml version="1.0"?>
<!-- One period of a wave for the Unitree H1 from its wave-ready posture: the elbow swings. -->
<trajectory-set name="wave" interpolation="cubic" boundary="periodic">
  <joint-trajectory chains="rightarm">
    <!--                 pitch roll  yaw  elbow -->
    <waypoint time="0.00" positions="0  -1.2  0  1.2"/>
    <waypoint time="0.25" positions="0  -1.2  0  0.9"/>
    <waypoint time="0.50" positions="0  -1.2  0  1.2"/>
    <waypoint time="0.75" positions="0  -1.2  0  1.5"/>
    <waypoint time="1.00" positions="0  -1.2  0  1.2"/>
  </joint-trajectory>
</trajectory-set>
