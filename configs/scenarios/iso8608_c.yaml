# ISO 8608 class C (average) road at 72 km/h, seeded.
name: iso8608_c
description: "ISO 8608 class C at 72 km/h (20 m/s), seed 1"
duration: 20.0
road:
  type: iso8608
  iso_class: C
  speed_kmh: 72
  seed: 1
  duration_s: 20
controller:
  mode: fixed
  gains_preset: recommended
