<?xml version="1.0"?>
<!-- The paper's two demonstrations (Figs. 4-7) as macro tasks, with the task programs they combine:
     the same machines as examples/common/taskmatrix_demo/demo_scenarios.hpp builds in C++. Robot-independent: every robot
     supplies its own postures/ and motions/ (docs/matrix-format.md). -->
<task-matrix>
  <conditions>
    <postural name="ready-to-wave" posture="wave-posture.xml"/>
  </conditions>
  <tasks>
    <procedural name="reach" library="reach.so" kinematic-chain="singlearm base?"/>
    <procedural name="grasp" library="grasp.so" kinematic-chain="singlehand"/>
    <procedural name="release" library="release.so" kinematic-chain="singlehand"/>
    <!-- The arm part of the rest posture (mirrored when the left arm is granted). -->
    <postural name="arm-to-rest" kinematic-chain="singlearm" posture="rest.xml" posture-chains="rightarm"/>
    <postural name="get-ready-to-wave" kinematic-chain="singlearm" posture="wave-posture.xml"/>
    <pcanned name="wave" kinematic-chain="singlearm" trajectory-set="wave.xml" parameters="duration=float period=float"
             preconditions="ready-to-wave"/>
    <procedural name="facing" library="facing.so" kinematic-chain="base"/>
    <!-- A bow on whatever chains the robot's own bow.xml drives (the head and legs of a humanoid,
         the head and arms of the dual-arm robot); not applicable where a robot has no bow. -->
    <acanned name="bow" trajectory-set="bow.xml" parameters="duration=float"/>

    <!-- Pick-and-place (paper Fig. 4), with its recovery path: when the object cannot be grasped
         (the reach for its grasp pose finds none, or the closing hand does not hold it), let go and
         bring the arm back to rest. -->
    <macro name="pick-and-place" kinematic-chain="singlearm singlehand base?">
      <parameter name="object" type="object"/>
      <parameter name="place" type="vector"/>
      <state name="let-go-first" task="release"/>
      <state name="reach-object" task="reach">
        <wire parameter="object" from-parameter="object"/>
      </state>
      <state name="grasp" task="grasp">
        <wire parameter="object" from-parameter="object"/>
      </state>
      <state name="reach-place" task="reach">
        <wire parameter="place" from-parameter="place"/>
      </state>
      <state name="release" task="release" final="true"/>
      <state name="let-go" task="release"/>
      <state name="retreat" task="arm-to-rest" final="true" outcome="recovered"/>
      <transition from="start" on="task-complete" execute="let-go-first" when="holding > 0"/>
      <transition from="start" on="task-complete" execute="reach-object" when="holding == 0"/>
      <transition from="let-go-first" on="task-complete" execute="reach-object"/>
      <transition from="reach-object" on="task-complete" execute="grasp"/>
      <transition from="grasp" on="task-complete" execute="reach-place"/>
      <transition from="reach-place" on="task-complete" execute="release"/>
      <transition from="reach-object" on="task-failed" execute="let-go"/>
      <transition from="grasp" on="task-failed" execute="let-go"/>
      <transition from="let-go" on="task-complete" execute="retreat"/>
    </macro>

    <!-- Facing-and-waving (paper Fig. 6). Facing says goal-achieved each time it comes round to the
         person: get ready only once. -->
    <macro name="facing-and-waving" kinematic-chain="base singlearm">
      <parameter name="person" type="person"/>
      <parameter name="waves" type="float" default="3.0"/>
      <state name="facing" task="facing">
        <wire parameter="person" from-parameter="person"/>
      </state>
      <state name="get-ready-to-wave" task="get-ready-to-wave"/>
      <state name="wave" task="wave" final="true">
        <wire parameter="duration" from-parameter="waves"/>
        <set parameter="period" value="1.0"/>
      </state>
      <transition from="start" on="task-complete" execute="facing"/>
      <transition from="facing" on="goal-achieved" execute="get-ready-to-wave"
                  when="get_ready_to_wave_done == 0 &amp;&amp; not(get_ready_to_wave_active)"/>
      <transition from="get-ready-to-wave" on="task-complete" execute="wave"/>
      <transition from="wave" on="task-complete" terminate="facing"/>
    </macro>

    <!-- The greeting (paper Fig. 3): a bow, then a wave. The bow's chains are the robot's (those its
         bow.xml drives), so the machine declares none and reserves what its states' tasks need. -->
    <macro name="greeting">
      <parameter name="waves" type="float" default="2.0"/>
      <state name="bow" task="bow">
        <set parameter="duration" value="3.0"/>
      </state>
      <state name="get-ready-to-wave" task="get-ready-to-wave"/>
      <state name="wave" task="wave" final="true">
        <wire parameter="duration" from-parameter="waves"/>
        <set parameter="period" value="1.0"/>
      </state>
      <transition from="start" on="task-complete" execute="bow"/>
      <transition from="bow" on="task-complete" execute="get-ready-to-wave"/>
      <transition from="get-ready-to-wave" on="task-complete" execute="wave"/>
    </macro>
  </tasks>
</task-matrix>
