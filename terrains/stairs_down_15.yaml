# The 0.15 m stairs of the paper's qualitative experiments, descending (also a step of bench/stairs_sweep.yaml).
description: "stairs down: tread 0.25 m, riser 0.15 m"
generator: stairs
stairs:
  direction: down
  tread: 0.25
  riser: 0.15
