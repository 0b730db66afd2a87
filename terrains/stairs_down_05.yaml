# A lower flight than the paper's (0.05 m risers, the paper's 0.25 m tread), not in the paper suite:
# with the 0.15 and 0.20 m flights it measures how a policy's success falls with the riser height
# (bench/stairs_sweep.yaml).
description: "stairs down: tread 0.25 m, riser 0.05 m"
generator: stairs
stairs:
  direction: down
  tread: 0.25
  riser: 0.05
