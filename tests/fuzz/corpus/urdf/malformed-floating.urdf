<robot name="f"><link name="world"/><link name="body"/><joint name="free" type="floating"><parent link="world"/><child link="body"/></joint></robot>
