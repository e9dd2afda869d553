<tasks>
<pcanned name="a" trajectory-set="wave.xml" name="b"/>
</tasks>
