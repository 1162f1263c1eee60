joints:
  jointX: {sweep: circ1}
