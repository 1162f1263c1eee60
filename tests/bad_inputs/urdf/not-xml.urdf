<robot name="broken"><link name="a"></robot
