# The paper's Stepping-Stones-Easy (0.80 m stones, 0.05 m gaps, level tops) scaled to the Unitree Go2
# by the leg length ratio k = 0.6955 (docs/go2.md), the per-trial jitter too.
description: "Go2 Stepping-Stones-Easy: 0.556 m stones, 0.035 m gaps (paper x 0.6955)"
generator: stepping_stones
stepping_stones:
  stone_length: 0.556
  stone_width: 0.556
  gap: 0.035
  columns: 3
  height_range: 0.0
  jitter: 0.007
