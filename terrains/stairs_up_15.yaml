# The 0.15 m stairs of the paper's qualitative experiments (also a step of bench/stairs_sweep.yaml).
description: "stairs up: tread 0.25 m, riser 0.15 m"
generator: stairs
stairs:
  direction: up
  tread: 0.25
  riser: 0.15
