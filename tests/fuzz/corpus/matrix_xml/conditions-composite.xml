<conditions>
  <postural name="ready-to-wave" posture="wave-posture.xml" position-tolerance="0.02"/>
  <chains-free name="arm-free" chains="singlearm"/>
  <not name="not-waving" of="ready-to-wave"/>
  <all name="arm-ready" of="arm-free not-waving fuzz-known-free"/>
  <any name="either" of="arm-ready fuzz-known-rest"/>
</conditions>
