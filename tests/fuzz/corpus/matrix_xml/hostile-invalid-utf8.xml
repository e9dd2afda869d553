<tasks>
<pcanned name="wÿÀ¯" trajectory-set="wave.xml"/>
</tasks>
