# Gain preset written by `hil tune` (tools/tune). Load it from a scenario with
#   controller: {mode: fixed, gains_preset: best_road1_f}
# or controller.gains_file: <path>. `gains:` keys in the scenario still override.
name: best_road1_f
description: "fixed cascade gains tuned by hil tune (seed 1, 121 evaluations, cost 1.93671)"
tuned_on:
  - "configs/scenarios/paper_road1.yaml --set road.filter.enabled=true"
command: "./build-tune/bin/hil-tune --config configs/scenarios/paper_road1.yaml --set road.filter.enabled=true --name best_road1_f --evals 120 --seed 1 --threads 1 --log-level warn"
gains:
  lambda1: 15.1386
  lambda2: 12.8108
  lambda3: 0.388573
  eps_force: 21.3242
  phi_force: 0.814693
  lambda4: 1.99598
  lambda5: 7.6546
  eps_valve: 94426.8
  phi_valve: 757.91
metrics:
  - scenario: "configs/scenarios/paper_road1.yaml --set road.filter.enabled=true"
    passive_rms_body_accel_mps2: 1.0767
    passive_rms_wk_body_accel_mps2: 0.58937
    rms_body_accel_mps2: 1.606
    rms_wk_body_accel_mps2: 1.4038
    peak_z_s_m: 0.06819
    max_susp_travel_m: 0.061503
    peak_f_a_n: 3007.1
    time_at_force_limit_s: 0
    fraction_i_sv_clipped: 0.053857
