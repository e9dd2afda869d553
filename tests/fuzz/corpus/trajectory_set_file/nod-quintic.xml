<trajectory-set name="nod" interpolation="quintic" boundary="rest">
  <joint-trajectory chains="head" joints="neck_tilt">
    <waypoint time="0" positions="0"/>
    <waypoint time="0.5" positions="0.3"/>
    <waypoint time="1" positions="0"/>
  </joint-trajectory>
  <joint-trajectory chains="rightarm leftarm" interpolation="stop-at-waypoints">
    <waypoint time="0" positions="0 0 0 0 0 0 0 0 0 0"/>
    <waypoint time="2" positions="0.1 0 0 -0.2 0 0.1 0 0 -0.2 0"/>
  </joint-trajectory>
</trajectory-set>
