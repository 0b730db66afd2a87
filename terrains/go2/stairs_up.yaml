# The paper's Stairs-Up (tread 0.25 m, riser 0.20 m) scaled to the Unitree Go2 by the leg length
# ratio k = 0.6955 (docs/go2.md). IsaacLab's Go2 rough task trains stairs of 0.05-0.23 m risers on
# 0.30 m treads (not scaled from its ANYmal's): this riser is inside that range, this tread shorter.
description: "Go2 Stairs-Up: tread 0.174 m, riser 0.139 m (paper x 0.6955)"
generator: stairs
stairs:
  direction: up
  tread: 0.174
  riser: 0.139
