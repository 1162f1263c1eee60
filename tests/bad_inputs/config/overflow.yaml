joints:
  joint1: {velocity: 1e400}
