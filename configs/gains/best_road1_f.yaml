# Gain preset written by `hil tune` (tools/tune). Load it from a scenario with
#   controller: {mode: fixed, gains_preset: best_road1_f}
# or controller.gains_file: <path>. `gains:` keys in the scenario still override.
name: best_road1_f
description: "fixed cascade gains tuned by hil tune (seed 1, 120 evaluations, cost 0.136822)"
tuned_on:
  - "configs/scenarios/paper_road1.yaml --set road.filter.enabled=true"
command: "./build/bin/hil-tune --config configs/scenarios/paper_road1.yaml --set road.filter.enabled=true --name best_road1_f --evals 120 --seed 1 --threads 1 --log-level warn"
gains:
  lambda1: 15.0394
  lambda2: 6.8276
  lambda3: 0.485991
  eps_force: 50.2976
  phi_force: 0.595047
  lambda4: 1.10687
  lambda5: 23.8802
  eps_valve: 127656
  phi_valve: 643.295
metrics:
  - scenario: "configs/scenarios/paper_road1.yaml --set road.filter.enabled=true"
    passive_rms_body_accel_mps2: 1.0767
    passive_rms_wk_body_accel_mps2: 0.58937
    rms_body_accel_mps2: 0.1132
    rms_wk_body_accel_mps2: 0.099315
    peak_z_s_m: 0.0019361
    max_susp_travel_m: 0.068159
    peak_f_a_n: 1375
    time_at_force_limit_s: 0
    fraction_i_sv_clipped: 0.0054286
