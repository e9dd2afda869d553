<?xml version="1.0"?>
<!-- A bow: from rest, hips flex and the head tilts down (the bow posture), hold, and back.
     Played once by the canned aperiodic task `bow` over the requested duration. -->
<trajectory-set name="bow" interpolation="quintic" boundary="rest">
  <joint-trajectory chains="head" joints="neck_pan neck_tilt">
    <waypoint time="0.0" positions="0 0"/>
    <waypoint time="1.0" positions="0 0.5"/>
    <waypoint time="2.0" positions="0 0.5"/>
    <waypoint time="3.0" positions="0 0"/>
  </joint-trajectory>
  <joint-trajectory chains="rightleg leftleg"
      joints="r_hip_yaw r_hip_roll r_hip_pitch r_knee r_ankle_pitch r_ankle_roll l_hip_yaw l_hip_roll l_hip_pitch l_knee l_ankle_pitch l_ankle_roll">
    <waypoint time="0.0" positions="0 0 -0.05 0.1 -0.05 0  0 0 -0.05 0.1 -0.05 0"/>
    <waypoint time="1.0" positions="0 0 -0.55 0.1 -0.05 0  0 0 -0.55 0.1 -0.05 0"/>
    <waypoint time="2.0" positions="0 0 -0.55 0.1 -0.05 0  0 0 -0.55 0.1 -0.05 0"/>
    <waypoint time="3.0" positions="0 0 -0.05 0.1 -0.05 0  0 0 -0.05 0.1 -0.05 0"/>
  </joint-trajectory>
</trajectory-set>
