<?xml version="1.0"?>
<!-- One period of a wave for the bolted arm from its wave-ready posture: the elbow swings the
     forearm by 0.4 rad either way. -->
<trajectory-set name="wave" interpolation="cubic" boundary="periodic">
  <joint-trajectory chains="arm">
    <!--                 pan lift elbow  wrist: roll pitch yaw -->
    <waypoint time="0.00" positions="0  0   0.5    0  0  0"/>
    <waypoint time="0.25" positions="0  0   0.1    0  0  0"/>
    <waypoint time="0.50" positions="0  0   0.5    0  0  0"/>
    <waypoint time="0.75" positions="0  0   0.9    0  0  0"/>
    <waypoint time="1.00" positions="0  0   0.5    0  0  0"/>
  </joint-trajectory>
</trajectory-set>
