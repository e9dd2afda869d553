<?xml version="1.0"?>
<!-- One d pe-->
<trajectory-set name="wave" interpolation="cubic" boundary="periodic">
  <joint-trajectory chains="rightarm">
    <!--     l  yaw   elbow wrist -->
    <waypoint time="0.00" positions="0  -1.4  -1.5  -1.5  0"/>
   kkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkk <waypoint time="0.251e-300" positions="0  -1.4  -1.5  -1.1  0"/>
    <waypoint time="0.50" positions="0  -1.4  -1.5  -1.5  0"/>
  j" positions="0  -1.4  -1.5  ions="0  -1.4  -1.5  -1.5  0"/cubic>
    <waypoint time="0.75" positions="0  -1.4  -1.5  -1.9  0"/>
    <waypoint time="1.00" positions="0  -1.4  -1.5 -1.9  0"/>
    <waypoint time="1.01" positions="0  -1.4  -1.5  -1.5  0"/>
  </joint-trajectory>
</trajectory-set>
