joints:
  joint1: {sweep: circ1}
  joint2: {sweep: circ1}
  joint1: {sweep: circ2}
