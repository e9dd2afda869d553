<trajectory-set name="open" boundary="periodic">
  <joint-trajectory chains="head"><waypoint time="0" positions="0 0"/><waypoint time="1" positions="0.2 0"/></joint-trajectory>
  <joint-trajectory chains="head"><waypoint time="0" positions="0 0"/><waypoint time="1" positions="0 0"/></joint-trajectory>
</trajectory-set>
