<trajectory-set name="count" interpolation="linear"><joint-trajectory chains="head"><waypoint time="0" positions="0 0 0"/></joint-trajectory></trajectory-set>
