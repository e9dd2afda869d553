<?xml version="1.0"?>
<task-matrix>
  <conditions>
    <chains-free name="arm-and-base" chains="singlearm base?"/>
    <chains-free name="only-optional" chains="base? singleleg?"/>
  </conditions>
  <tasks>
    <procedural name="reach" library="reach.so" kinematic-chain="singlearm base?"/>
    <procedural name="reach-written-plain" library="reach.so" kinematic-chain="singlearm base"/>
    <postural name="wrong-order" kinematic-chain="base? singlearm" posture="rest.xml"/>
    <postural name="bare-mark" kinematic-chain="singlearm ?" posture="rest.xml"/>
    <postural name="double-mark" kinematic-chain="singlearm base??" posture="rest.xml"/>
    <macro name="merged">
      <state name="a" task="reach"/>
      <transition from="start" on="task-complete" execute="a"/>
    </macro>
  </tasks>
</task-matrix>
