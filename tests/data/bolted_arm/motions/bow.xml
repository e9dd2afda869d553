<?xml version="1.0"?>
<!-- A bow for the bolted arm (its nod, with nothing else to bow with): from its rest posture the
     shoulder tips the arm 0.4 rad further forward, holds, and comes back. Played by the canned
     aperiodic task `bow`. -->
<trajectory-set name="bow" interpolation="quintic" boundary="rest">
  <joint-trajectory chains="arm" joints="shoulder_lift">
    <waypoint time="0.0" positions="0.4"/>
    <waypoint time="1.0" positions="0.8"/>
    <waypoint time="2.0" positions="0.8"/>
    <waypoint time="3.0" positions="0.4"/>
  </joint-trajectory>
</trajectory-set>
