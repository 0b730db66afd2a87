description: "15 deg downhill ramp"
generator: slope
slope:
  angle_deg: 15
  direction: down
