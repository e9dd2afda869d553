<conditions>
<postural name="ready-to-wave" posture="wave-posture.xml" />
<postural name="ready-to-grasp" posture="hand-pregrasp.xml" />
</conditions>

<tasks>
<postural name="get-ready-to-wave" kinematic-chain="singlearm"
posture="wave-posture.xml" />
<pcanned name="wave" parameters="duration=float period=float"
preconditions="ready-to-wave" kinematic-chain="rightarm"
trajectory-set="wave.xml" />
<postural name="ungrasp" kinematic-chain="singlehand"
posture="ungrasp-posture.xml" />
<procedural name="grasp" library="grasp.so"
kinematic-chain="singlehand" parameters="duration=float"
procedural-parameters="posture=grasp-posture.xml" />
<procedural name="reach" library="reach.so"
kinematic-chain="singlearm base" />
</tasks>
