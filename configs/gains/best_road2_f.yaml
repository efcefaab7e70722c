# Gain preset written by `hil tune` (tools/tune). Load it from a scenario with
#   controller: {mode: fixed, gains_preset: best_road2_f}
# or controller.gains_file: <path>. `gains:` keys in the scenario still override.
name: best_road2_f
description: "fixed cascade gains tuned by hil tune (seed 1, 100 evaluations, cost 8.96383)"
tuned_on:
  - "configs/scenarios/paper_road2_step.yaml --set road.filter.enabled=true"
command: "./build/bin/hil-tune --config configs/scenarios/paper_road2_step.yaml --set road.filter.enabled=true --name best_road2_f --evals 100 --seed 1 --threads 1 --log-level warn"
gains:
  lambda1: 13.2016
  lambda2: 12.3625
  lambda3: 0.987032
  eps_force: 40.6194
  phi_force: 1.70104
  lambda4: 0.08298
  lambda5: 23.7082
  eps_valve: 163769
  phi_valve: 414.535
metrics:
  - scenario: "configs/scenarios/paper_road2_step.yaml --set road.filter.enabled=true"
    passive_rms_body_accel_mps2: 1.3638
    passive_rms_wk_body_accel_mps2: 0.76622
    rms_body_accel_mps2: 0.93453
    rms_wk_body_accel_mps2: 0.61207
    peak_z_s_m: 0.17688
    max_susp_travel_m: 0.10534
    peak_f_a_n: 1455.9
    time_at_force_limit_s: 0
    fraction_i_sv_clipped: 0.046
