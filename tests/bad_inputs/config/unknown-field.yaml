joints:
  joint1: {swep: circ1}
