# GeCCo paper, Stepping-Stones: 0.35 m x 0.35 m stones, 0.20 m gaps, stone heights differing by up
# to 0.10 m (tops uniform in +-0.05 m about the platforms, drawn per trial). Five columns, the middle
# one on the course line: a +-0.10 m stance lands on the centre column with 0.075 m to spare.
description: "paper Stepping-Stones: 0.35 m stones, 0.20 m gaps, tops within 0.10 m"
generator: stepping_stones
stepping_stones:
  stone_length: 0.35
  stone_width: 0.35
  gap: 0.20
  columns: 5
  height_range: 0.10
  jitter: 0.02     # (ours) per-trial shift of each stone, x and y, m
