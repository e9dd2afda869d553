<!DOCTYPE tasks [
<!ENTITY e "&#x61;&#x61;">
]>
<tasks>
<pcanned name="&e;" trajectory-set="wave.xml"/>
</tasks>
