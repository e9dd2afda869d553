<task-matrix>
  <tasks>
    <macro name="face-twice" kinematic-chain="base">
      <parameter name="person" type="person"/>
      <parameter name="n" type="int" default="2"/>
      <state name="one" task="fuzz-known-facing"><wire parameter="person" from-parameter="person"/></state>
      <state name="two" task="fuzz-known-facing" final="true"><wire parameter="person" from-parameter="person"/></state>
      <transition from="start" on="task-complete" execute="one" when="n > 0 &amp;&amp; t >= 0"/>
      <transition from="one" on="goal-achieved" execute="two" when="not(two_active) || failures"/>
      <transition from="two" on="task-complete" terminate="one"/>
    </macro>
  </tasks>
</task-matrix>
