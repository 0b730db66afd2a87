# rough.yaml scaled to the Unitree Go2 by the leg length ratio k = 0.6955 (docs/go2.md): heights
# uniform over {0.014, 0.028, ..., 0.070} m on a 0.070 m grid (ANYmal's 0.02-0.10 m on 0.1 m).
# IsaacLab's Go2 rough task trains 0.01-0.06 m on 0.1 m (its ANYmal 0.02-0.10 m): this top is 1 cm
# above its hardest level.
description: "Go2 random heightfield, 0.014-0.070 m on a 0.07 m grid (rough x 0.6955)"
generator: rough
rough:
  spacing: 0.070
  noise_min: 0.014
  noise_max: 0.070
  noise_step: 0.014
  border_samples: 1
