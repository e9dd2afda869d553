<conditions>
<chains-free name=" free " chains="base"/>
</conditions>
