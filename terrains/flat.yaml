# Flat ground: the control terrain (every policy should walk 5 m here).
description: "flat ground, 5 m course"
generator: flat
