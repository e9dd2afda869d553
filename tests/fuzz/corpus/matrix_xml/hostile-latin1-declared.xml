<?xml version="1.0" encoding="ISO-8859-1"?>
<tasks>
<pcanned name="café" trajectory-set="wave.xml"/>
</tasks>
