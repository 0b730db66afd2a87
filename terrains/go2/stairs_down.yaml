# The paper's Stairs-Down scaled to the Unitree Go2 by the leg length ratio k = 0.6955 (docs/go2.md).
description: "Go2 Stairs-Down: tread 0.174 m, riser 0.139 m (paper x 0.6955)"
generator: stairs
stairs:
  direction: down
  tread: 0.174
  riser: 0.139
