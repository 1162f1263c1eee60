# shared settings through an anchor and merge keys
bodies:
  base: &three {points: 3}
  link1: *three
  link2: {<<: *three}
joints:
  joint1: &arm {sweep: circ1, acceleration: 20}
  joint2: {<<: *arm, sweep: circ2}
