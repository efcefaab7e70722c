# A smooth 5 cm cosine bump crossed in 0.5 s.
name: bump
description: "Cosine bump, 5 cm over 0.5 s at 1 s"
duration: 5.0
road:
  type: bump
  height_m: 0.05
  length_s: 0.5
  start_s: 1.0
controller:
  mode: fixed
  gains_preset: recommended
