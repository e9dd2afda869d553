<?xml version="1.0"?>
<!-- The captured wave (robots/capture/wave.bvh) on the humanoid26's right arm. The skeleton is
     Y up and faces +Z; the robot is Z up and faces +X, so a robot joint about its y axis turns
     about the skeleton's x, about its x the skeleton's z, about its z the skeleton's y. The
     shoulder's three joints (pitch, then roll, then yaw, as the URDF nests them) are the Euler
     decomposition of the upper arm's rotation in that order; the elbow and the wrist are the
     twists of the forearm and the hand about their axes. The clip is one period of the wave. -->
<bvh-mapping name="wave" chains="rightarm" interpolation="cubic" boundary="periodic" every="3">
  <map bvh="RightArm" joints="r_shoulder_pitch r_shoulder_roll r_shoulder_yaw" axes="x z y"/>
  <map bvh="RightForeArm" joints="r_elbow" axes="x"/>
  <map bvh="RightHand" joints="r_wrist" axes="y"/>
</bvh-mapping>
