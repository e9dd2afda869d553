<tasks><procedural name="face" library="facing.so" kinematic-chain="base" tags="social"/></tasks>
