# Gain preset written by `hil tune` (tools/tune). Load it from a scenario with
#   controller: {mode: fixed, gains_preset: best_iso}
# or controller.gains_file: <path>. `gains:` keys in the scenario still override.
name: best_iso
description: "fixed cascade gains tuned by hil tune (seed 1, 200 evaluations, cost 0.993039)"
tuned_on:
  - "configs/scenarios/iso8608_c.yaml --set road.filter.enabled=true"
command: "./build-tune/bin/hil-tune --config configs/scenarios/iso8608_c.yaml --set road.filter.enabled=true --duration 8 --name best_iso --evals 200 --restarts 1 --seed 1 --threads 1 --log-level warn"
gains:
  lambda1: 8.12005
  lambda2: 19.165
  lambda3: 1.74206
  eps_force: 38.4323
  phi_force: 1.11789
  lambda4: 1.72
  lambda5: 4.67016
  eps_valve: 107008
  phi_valve: 378.274
metrics:
  - scenario: "configs/scenarios/iso8608_c.yaml --set road.filter.enabled=true"
    passive_rms_body_accel_mps2: 0.98661
    passive_rms_wk_body_accel_mps2: 0.57482
    rms_body_accel_mps2: 0.9001
    rms_wk_body_accel_mps2: 0.8033
    peak_z_s_m: 0.060897
    max_susp_travel_m: 0.057468
    peak_f_a_n: 1573.4
    time_at_force_limit_s: 0
    fraction_i_sv_clipped: 0.17785
