<tasks>
<pcanned name="w&#10;error: forged" trajectory-set="wave.xml"/>
</tasks>
