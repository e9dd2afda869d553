<?xml version="1.0"?>
<!-- The captured bow (robots/capture/bow.bvh) on the humanoid26's head and legs: the performer's
     hips flex over upright legs, so each thigh's rotation relative to the pelvis is the robot's
     hip (yaw, roll, pitch, as the URDF nests them); the neck pans and tilts. Axes as in
     wave.mapping.xml (robot y about the skeleton's x, robot x about its z, robot z about its y).
     Every third frame (10 per second) is a way-point, joined by rest-to-rest quintics. -->
<bvh-mapping name="bow" chains="head rightleg leftleg" interpolation="quintic" boundary="rest" every="3">
  <map bvh="Neck" joints="neck_pan neck_tilt" axes="y x"/>
  <map bvh="RightUpLeg" joints="r_hip_yaw r_hip_roll r_hip_pitch" axes="y z x"/>
  <map bvh="RightLeg" joints="r_knee" axes="x"/>
  <map bvh="RightFoot" joints="r_ankle_pitch r_ankle_roll" axes="x z"/>
  <map bvh="LeftUpLeg" joints="l_hip_yaw l_hip_roll l_hip_pitch" axes="y z x"/>
  <map bvh="LeftLeg" joints="l_knee" axes="x"/>
  <map bvh="LeftFoot" joints="l_ankle_pitch l_ankle_roll" axes="x z"/>
</bvh-mapping>
