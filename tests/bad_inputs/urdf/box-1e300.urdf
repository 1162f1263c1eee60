<robot name="r"><link name="a"><collision><geometry><box size="1e300 1 1"/></geometry></collision></link></robot>
