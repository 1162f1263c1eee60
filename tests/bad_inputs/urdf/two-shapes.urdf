<robot name="r"><link name="a"><collision><geometry><box size="1 1 1"/>
<sphere radius="3"/></geometry></collision></link></robot>
