# The 0.15 m stairs of the paper's qualitative experiments.
description: "stairs up: tread 0.25 m, riser 0.15 m"
generator: stairs
stairs:
  direction: up
  tread: 0.25
  riser: 0.15
