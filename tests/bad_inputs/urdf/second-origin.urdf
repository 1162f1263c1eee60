<robot name="r"><link name="a"><collision><origin xyz="1 0 0"/><origin xyz="0 5 0"/><geometry><box size="1 1 1"/></geometry></collision></link></robot>
