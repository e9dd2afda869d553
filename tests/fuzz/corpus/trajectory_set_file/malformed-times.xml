<trajectory-set name="bad-times">
  <joint-trajectory chains="head">
    <waypoint time="0.5" positions="0 0"/>
    <waypoint time="0.5" positions="0 0.1"/>
  </joint-trajectory>
</trajectory-set>
