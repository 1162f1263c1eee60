joints:
  joint1: {sweep: circ1}
---
joints:
  joint2: {sweep: circ1}
