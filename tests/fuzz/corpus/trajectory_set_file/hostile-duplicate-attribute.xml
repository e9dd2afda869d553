<?xml version="1.0"?>
<!-- One period of a wave from the wave-ready posture: the forearm swings side to side about the
     elbow. Played by the canned periodic task `wave` at the requested period and duration. -->
<trajectory-set name="again" name="wave" interpolation="cubic" boundary="periodic">
  <joint-trajectory chains="rightarm">
    <!--                 shoulder_pitch roll  yaw   elbow wrist -->
    <waypoint time="0.00" positions="0  -1.4  -1.5  -1.5  0"/>
    <waypoint time="0.25" positions="0  -1.4  -1.5  -1.1  0"/>
    <waypoint time="0.50" positions="0  -1.4  -1.5  -1.5  0"/>
    <waypoint time="0.75" positions="0  -1.4  -1.5  -1.9  0"/>
    <waypoint time="1.00" positions="0  -1.4  -1.5  -1.5  0"/>
  </joint-trajectory>
</trajectory-set>
