# Gain preset written by `hil tune` (tools/tune). Load it from a scenario with
#   controller: {mode: fixed, gains_preset: best_road2_f}
# or controller.gains_file: <path>. `gains:` keys in the scenario still override.
name: best_road2_f
description: "fixed cascade gains tuned by hil tune (seed 1, 101 evaluations, cost 3.27769)"
tuned_on:
  - "configs/scenarios/paper_road2_step.yaml --set road.filter.enabled=true"
command: "./build-tune/bin/hil-tune --config configs/scenarios/paper_road2_step.yaml --set road.filter.enabled=true --name best_road2_f --evals 100 --seed 1 --threads 1 --log-level warn"
gains:
  lambda1: 21.7199
  lambda2: 9.65681
  lambda3: 0.887959
  eps_force: 40.2217
  phi_force: 1.19524
  lambda4: 1.18107
  lambda5: 10.5937
  eps_valve: 102551
  phi_valve: 363.52
metrics:
  - scenario: "configs/scenarios/paper_road2_step.yaml --set road.filter.enabled=true"
    passive_rms_body_accel_mps2: 1.3638
    passive_rms_wk_body_accel_mps2: 0.76622
    rms_body_accel_mps2: 2.2462
    rms_wk_body_accel_mps2: 1.906
    peak_z_s_m: 0.11124
    max_susp_travel_m: 0.10002
    peak_f_a_n: 3413
    time_at_force_limit_s: 0.119
    fraction_i_sv_clipped: 0.045143
