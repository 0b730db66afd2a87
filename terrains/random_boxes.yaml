# IsaacLab's MeshRandomGrid: 0.45 m cells, tops uniform in +-g; g = 0.10 m is mid-range of 0.05-0.20.
description: "IsaacLab-style random boxes: 0.45 m grid, tops within +-0.10 m"
generator: random_boxes
random_boxes:
  grid_width: 0.45
  height: 0.10
