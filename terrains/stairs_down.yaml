# GeCCo paper, Stairs-Down: the same staircase, descending.
description: "paper Stairs-Down: tread 0.25 m, riser 0.20 m"
generator: stairs
stairs:
  direction: down
  tread: 0.25
  riser: 0.20
