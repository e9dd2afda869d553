<tasks><macro name="m" kinematic-chain="base"><state name="s" task="fuzz-known-facing" final="true"><set parameter="person" value="bob"/></state>
<transition from="start" on="task-complete" execute="s" when="holding &gt;&gt; ("/></macro></tasks>
