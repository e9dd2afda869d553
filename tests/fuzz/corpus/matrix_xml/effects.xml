<task-matrix>
  <conditions>
    <postural name="ready-to-wave" posture="wave-posture.xml"/>
  </conditions>
  <tasks>
    <procedural name="look" library="facing.so" kinematic-chain="base">
      <effect condition="ready-to-wave" value="false"/>
    </procedural>
    <postural name="get-ready" kinematic-chain="singlearm" posture="wave-posture.xml">
      <effect condition="ready-to-wave"/>
    </postural>
  </tasks>
</task-matrix>
