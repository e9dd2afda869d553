<task-matrix>
  <conditions>
    <postural name="escape-absolute" posture="/dev/zero"/>
    <postural name="escape-climb" posture="../../../../../../etc/passwd"/>
    <postural name="inside-climb" posture="../postures/rest.xml"/>
  </conditions>
  <tasks>
    <pcanned name="escape-motion" kinematic-chain="singlearm" trajectory-set="../../../motions/wave.xml"/>
  </tasks>
</task-matrix>
