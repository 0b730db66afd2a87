# GeCCo paper, Narrow-Beam: a 0.30 m wide beam over a pit, at the platforms' height.
description: "paper Narrow-Beam: 0.30 m wide"
generator: beam
beam:
  width: 0.30
