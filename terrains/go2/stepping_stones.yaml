# The paper's Stepping-Stones (0.35 m stones, 0.20 m gaps, tops within 0.10 m) scaled to the Unitree
# Go2 by the leg length ratio k = 0.6955 (docs/go2.md), the per-trial jitter too. Five columns, the
# middle one on the course line: the Go2's +-0.0695 m stance lands on it with 0.052 m to spare
# (ANYmal's 0.075 m x k).
description: "Go2 Stepping-Stones: 0.243 m stones, 0.139 m gaps, tops within 0.070 m (paper x 0.6955)"
generator: stepping_stones
stepping_stones:
  stone_length: 0.243
  stone_width: 0.243
  gap: 0.139
  columns: 5
  height_range: 0.070
  jitter: 0.014
