<tasks>
<pcanned name="w&#0;x" trajectory-set="wave.xml"/>
</tasks>
