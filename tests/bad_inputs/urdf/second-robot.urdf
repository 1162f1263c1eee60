<robot name="r"><link name="a"><collision><geometry><box size="1 1 1"/></geometry></collision></link></robot>
<robot name="s"><link name="b"><collision><geometry><box size="1 1 1"/></geometry></collision></link></robot>
