<?xml version="1.0"?>
<!-- One period of a wave from the wave-ready posture: the forearm swings about the elbow (j4). -->
<trajectory-set name="wave" interpolation="cubic" boundary="periodic">
  <joint-trajectory chains="arm_r">
    <!--                 j1  j2    j3    j4    j5 j6 j7 -->
    <waypoint time="0.00" positions="0  -1.4  -1.5  -1.5  0  0  0"/>
    <waypoint time="0.25" positions="0  -1.4  -1.5  -1.1  0  0  0"/>
    <waypoint time="0.50" positions="0  -1.4  -1.5  -1.5  0  0  0"/>
    <waypoint time="0.75" positions="0  -1.4  -1.5  -1.9  0  0  0"/>
    <waypoint time="1.00" positions="0  -1.4  -1.5  -1.5  0  0  0"/>
  </joint-trajectory>
</trajectory-set>
