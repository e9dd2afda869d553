<?xml version="1.0"?>
<!-- A bow for the Unitree H1 (its torso joint only turns): the hips flex 0.35 rad, which over
     standing legs pitches the pelvis and torso forward, hold, and back. Negative hip pitch is
     flexion (the thigh toward the chest), as for the humanoid26. Played by the canned aperiodic
     task `bow`. -->
<trajectory-set name="bow" interpolation="quintic" boundary="rest">
  <joint-trajectory chains="leftleg rightleg" joints="left_hip_pitch_joint right_hip_pitch_joint">
    <waypoint time="0.0" positions="0 0"/>
    <waypoint time="1.0" positions="-0.35 -0.35"/>
    <waypoint time="2.0" positions="-0.35 -0.35"/>
    <waypoint time="3.0" positions="0 0"/>
  </joint-trajectory>
</trajectory-set>
