<tasks>
  <procedural name="escape-plugin" library="/usr/lib/x86_64-linux-gnu/libc.so.6" kinematic-chain="base"/>
  <procedural name="climb-plugin" library="../../../../lib/libm.so.6" task="facing"/>
</tasks>
