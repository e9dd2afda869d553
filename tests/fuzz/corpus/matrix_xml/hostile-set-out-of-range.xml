<tasks>
<pcanned name="wave" trajectory-set="wave.xml"/>
<macro name="m" kinematic-chain="rightarm">
<parameter name="d" type="float" default="-1"/>
<state name="s" task="wave" final="true">
<wire parameter="duration" from-parameter="d"/>
<set parameter="period" value="1e308"/>
</state>
<transition from="start" execute="s"/>
</macro>
</tasks>
