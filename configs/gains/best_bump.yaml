# Gain preset written by `hil tune` (tools/tune). Load it from a scenario with
#   controller: {mode: fixed, gains_preset: best_bump}
# or controller.gains_file: <path>. `gains:` keys in the scenario still override.
name: best_bump
description: "fixed cascade gains tuned by hil tune (seed 1, 40 evaluations, cost 0.00207474)"
tuned_on:
  - "configs/scenarios/bump.yaml"
command: "./build/bin/hil-tune --config configs/scenarios/bump.yaml --name best_bump --evals 40 --seed 1 --threads 1 --log-level warn"
gains:
  lambda1: 30.6894
  lambda2: 16.0198
  lambda3: 1.0823
  eps_force: 56.2399
  phi_force: 0.159628
  lambda4: 0.94222
  lambda5: 7.9223
  eps_valve: 184837
  phi_valve: 309.125
metrics:
  - scenario: "configs/scenarios/bump.yaml"
    passive_rms_body_accel_mps2: 1.139
    passive_rms_wk_body_accel_mps2: 0.56044
    rms_body_accel_mps2: 0.0021754
    rms_wk_body_accel_mps2: 0.0012672
    peak_z_s_m: 1.3249e-05
    max_susp_travel_m: 0.051957
    peak_f_a_n: 784.03
    time_at_force_limit_s: 0
    fraction_i_sv_clipped: 0
