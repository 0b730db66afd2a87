# IsaacLab's random_rough (HfRandomUniform): heights uniform over {0.02, 0.04, ..., 0.10} m on a
# 0.1 m grid, one border row at 0.
description: "random heightfield, 0.02-0.10 m (IsaacLab random_rough)"
generator: rough
rough:
  spacing: 0.1
  noise_min: 0.02
  noise_max: 0.10
  noise_step: 0.02
  border_samples: 1
