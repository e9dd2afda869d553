<?xml version="1.0"?>
<!-- One period of a wave for the Unitree G1 from its wave-ready posture: the elbow swings the
     forearm up and down by 0.4 rad. -->
<trajectory-set name="wave" interpolation="cubic" boundary="periodic">
  <joint-trajectory chains="rightarm">
    <!--                 pitch roll yaw elbow  wrist: roll pitch yaw -->
    <waypoint time="0.00" positions="0  -1.2  0   0     0  0  0"/>
    <waypoint time="0.25" positions="0  -1.2  0  -0.4   0  0  0"/>
    <waypoint time="0.50" positions="0  -1.2  0   0     0  0  0"/>
    <waypoint time="0.75" positions="0  -1.2  0   0.4   0  0  0"/>
    <waypoint time="1.00" positions="0  -1.2  0   0     0  0  0"/>
  </joint-trajectory>
</trajectory-set>
