joints:
  joint1: {<<: circ1}
