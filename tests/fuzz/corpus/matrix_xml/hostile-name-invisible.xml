<tasks>
<pcanned name="w​‮" tags="a b" trajectory-set="wave.xml"/>
</tasks>
