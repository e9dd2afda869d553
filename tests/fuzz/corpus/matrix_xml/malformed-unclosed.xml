<task-matrix><tasks><procedural name="x" library="facing.so"
