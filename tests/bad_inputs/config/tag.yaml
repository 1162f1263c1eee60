joints:
  joint1: {sweep: !operator circ1}
