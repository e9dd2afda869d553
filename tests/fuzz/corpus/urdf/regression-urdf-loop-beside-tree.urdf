<robot name="loop-beside-tree"><link name="root"/><link name="arm"/><link name="x"/><link name="y"/>
<joint name="shoulder" type="revolute"><parent link="root"/><child link="arm"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
<joint name="xy" type="fixed"><parent link="x"/><child link="y"/></joint>
<joint name="yx" type="fixed"><parent link="y"/><child link="x"/></joint></robot>
