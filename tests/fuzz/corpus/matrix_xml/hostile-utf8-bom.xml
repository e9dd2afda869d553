<tasks>
<pcanned name="w" trajectory-set="wave.xml"/>
</tasks>
