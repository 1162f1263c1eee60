<?xml version="1.0"?>
<!-- A link name with the byte 0xC1 (never valid in UTF-8): found by the URDF fuzz target; the
     model JSON cannot hold it, and ssch-fit used to fail only after the fit. -->
<robot name="not-utf8">
  <link name="linkÁ">
    <collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision>
  </link>
</robot>
