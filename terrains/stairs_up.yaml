# GeCCo paper, Stairs-Up: step width (tread) 0.25 m, step height (riser) 0.20 m.
# The staircase fills the feature section, so the 5 m goal lies on the stairs.
description: "paper Stairs-Up: tread 0.25 m, riser 0.20 m"
generator: stairs
stairs:
  direction: up
  tread: 0.25
  riser: 0.20
