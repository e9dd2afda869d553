<?xml version="1.0"?>
<!-- A bow for the Unitree G1: the waist pitches forward 0.4 rad (of its 0.52), holds, and comes
     back, over the legs standing still. Played by the canned aperiodic task `bow`. -->
<trajectory-set name="bow" interpolation="quintic" boundary="rest">
  <joint-trajectory chains="torso" joints="waist_pitch_joint">
    <waypoint time="0.0" positions="0"/>
    <waypoint time="1.0" positions="0.4"/>
    <waypoint time="2.0" positions="0.4"/>
    <waypoint time="3.0" positions="0"/>
  </joint-trajectory>
</trajectory-set>
