# Road 2 of the paper: a 10 cm step. The paper gives no time: 1 s here.
name: paper_road2_step
description: "Paper road 2: 10 cm step at 1 s, printed (no tyre filter)"
duration: 7.0
road:
  type: step
  height_m: 0.10
  start_s: 1.0
  filter:
    enabled: false
controller:
  mode: fixed
  gains_preset: recommended
