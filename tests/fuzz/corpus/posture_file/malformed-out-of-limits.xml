<posture name="too-far" chains="head">
  <joint name="neck_pan" position="99"/>
  <joint name="neck_tilt" position="0"/>
</posture>
