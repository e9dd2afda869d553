<posture name="twice" chains="head"><joint name="neck_pan" position="0"/><joint name="neck_pan" position="0.1"/><joint name="neck_tilt" position="nan"/></posture>
