# The paper's Narrow-Beam (0.30 m) scaled to the Unitree Go2 by the leg length ratio k = 0.6955
# (docs/go2.md): the Go2's +-0.0695 m stance leaves its feet 0.035 m from the edges, the suite's
# edge margin (ANYmal's 0.05 m x k).
description: "Go2 Narrow-Beam: 0.209 m wide (paper x 0.6955)"
generator: beam
beam:
  width: 0.209
