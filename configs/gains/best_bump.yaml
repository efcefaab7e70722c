# Gain preset written by `hil tune` (tools/tune). Load it from a scenario with
#   controller: {mode: fixed, gains_preset: best_bump}
# or controller.gains_file: <path>. `gains:` keys in the scenario still override.
name: best_bump
description: "fixed cascade gains tuned by hil tune (seed 1, 41 evaluations, cost 0.124848)"
tuned_on:
  - "configs/scenarios/bump.yaml"
command: "./build-tune/bin/hil-tune --config configs/scenarios/bump.yaml --name best_bump --evals 40 --seed 1 --threads 1 --log-level info"
gains:
  lambda1: 15.9027
  lambda2: 8.22317
  lambda3: 2.06699
  eps_force: 26.4261
  phi_force: 1.12031
  lambda4: 1.27631
  lambda5: 6.01237
  eps_valve: 130744
  phi_valve: 614.412
metrics:
  - scenario: "configs/scenarios/bump.yaml"
    passive_rms_body_accel_mps2: 1.139
    passive_rms_wk_body_accel_mps2: 0.56044
    rms_body_accel_mps2: 0.11727
    rms_wk_body_accel_mps2: 0.082235
    peak_z_s_m: 0.011019
    max_susp_travel_m: 0.043706
    peak_f_a_n: 725.76
    time_at_force_limit_s: 0
    fraction_i_sv_clipped: 0.0344
