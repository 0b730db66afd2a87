# IsaacLab's MeshPyramidStairs along a course: step width 0.3 m, 6 steps up, a landing, 6 steps
# down; 0.14 m is the middle of IsaacLab's 0.05-0.23 m step height range.
description: "IsaacLab-style pyramid stairs: 6 x 0.14 m up, 1 m landing, 6 down"
generator: stairs
stairs:
  direction: pyramid
  tread: 0.30
  riser: 0.14
  num_steps: 6
  top_length: 1.0
