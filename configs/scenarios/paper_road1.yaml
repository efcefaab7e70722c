# Road 1 of the paper (eq. 38): two half-sine pieces with jumps at 0.3, 1.8
# and 4.8 s, over 7 s. The cascade DSMC with this project's fixed gains.
name: paper_road1
description: "Paper road 1 (eq. 38), printed (no tyre filter)"
duration: 7.0
sim:
  rate_hz: 1000
  plant_step: 1.0e-4
road:
  type: paper1
  filter:
    enabled: false
controller:
  mode: fixed
  gains_preset: recommended
# Faults (docs/model.md §3): sensor kinds stuck, offset, drift, gain, noise,
# spikes, non_finite on a channel; actuator kinds spool_stuck, valve_gain,
# supply_pressure [Pa], leakage [1/s], bypass_stuck. E.g. the body
# accelerometer stuck from 2 s for 0.5 s, and the supply at half from 4 s:
# faults:
#   - {kind: stuck, channel: body_accel, start_s: 2.0, duration_s: 0.5}
#   - {kind: supply_pressure, start_s: 4.0, value: 5.17e6}
