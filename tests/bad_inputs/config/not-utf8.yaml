joints:
  joint1: {sweep: circ1}  # café
