<tasks>
<procedural name="face" library="facing.so"/>
<macro name="row">
<parameter name="who" type="person"/>
<state name="s0" task="face"><wire parameter="person" from-parameter="who"/></state>
<state name="s1" task="face"><wire parameter="person" from-parameter="who"/></state>
<state name="s2" task="face"><wire parameter="person" from-parameter="who"/></state>
<state name="s3" task="face"><wire parameter="person" from-parameter="who"/></state>
<state name="s4" task="face"><wire parameter="person" from-parameter="who"/></state>
<state name="s5" task="face"><wire parameter="person" from-parameter="who"/></state>
<state name="s6" task="face"><wire parameter="person" from-parameter="who"/></state>
<state name="s7" task="face"><wire parameter="person" from-parameter="who"/></state>
<state name="s8" task="face"><wire parameter="person" from-parameter="who"/></state>
<state name="s9" task="face"><wire parameter="person" from-parameter="who"/></state>
<state name="s10" task="face"><wire parameter="person" from-parameter="who"/></state>
<state name="s11" task="face"><wire parameter="person" from-parameter="who"/></state>
<state name="s12" task="face"><wire parameter="person" from-parameter="who"/></state>
<state name="s13" task="face"><wire parameter="person" from-parameter="who"/></state>
<state name="s14" task="face"><wire parameter="person" from-parameter="who"/></state>
<state name="s15" task="face"><wire parameter="person" from-parameter="who"/></state>
<state name="s16" task="face"><wire parameter="person" from-parameter="who"/></state>
<state name="s17" task="face"><wire parameter="person" from-parameter="who"/></state>
<state name="s18" task="face"><wire parameter="person" from-parameter="who"/></state>
<state name="s19" task="face" final="true"><wire parameter="person" from-parameter="who"/></state>
<transition from="start" execute="s0"/>
<transition from="s0" on="task-complete" execute="nowhere"/>
</macro>
</tasks>
