<tasks><procedural name="fuzz-known-facing" library="facing.so" kinematic-chain="base"/></tasks>
