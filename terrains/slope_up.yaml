# An uphill ramp over the whole feature section. IsaacLab's training slopes reach 0.4 rise/run
# (21.8 deg); 15 deg is mid-range.
description: "15 deg uphill ramp"
generator: slope
slope:
  angle_deg: 15
  direction: up
