# GeCCo paper, Stepping-Stones-Easy: stones 0.80 m wide, gaps 0.05 m. The paper gives no height
# spread for these, so the tops are level. Three columns, the middle one on the course line.
description: "paper Stepping-Stones-Easy: 0.80 m stones, 0.05 m gaps"
generator: stepping_stones
stepping_stones:
  stone_length: 0.80
  stone_width: 0.80
  gap: 0.05
  columns: 3
  height_range: 0.0
  jitter: 0.01     # (ours) per-trial shift of each stone, x and y, m
