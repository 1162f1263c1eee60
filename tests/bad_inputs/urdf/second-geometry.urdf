<robot name="r"><link name="a"><collision><geometry><box size="1 1 1"/></geometry><geometry><box size="5 5 5"/></geometry></collision></link></robot>
