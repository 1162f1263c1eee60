joints:
  joint1: [circ1, circ2
