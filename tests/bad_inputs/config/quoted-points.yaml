bodies:
  link1: {points: "4"}
