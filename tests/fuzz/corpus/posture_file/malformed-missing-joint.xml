<posture name="half" chains="rightarm leftarm">
  <joint name="r_shoulder_pitch" position="0"/>
</posture>
