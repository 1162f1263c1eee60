<robot name="case"><link name="a"><collision><geometry><mesh filename=""/></geometry></collision></link>
<link name="b"><collision><geometry><mesh filename=""/></geometry></collision></link>
<joint name="j" type="revolute"><parent link="a"/><child link="b"/><origin xyz="0 0 0.5"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint></robot>
