# Gain preset written by `hil tune` (tools/tune). Load it from a scenario with
#   controller: {mode: fixed, gains_preset: best_iso}
# or controller.gains_file: <path>. `gains:` keys in the scenario still override.
name: best_iso
description: "fixed cascade gains tuned by hil tune (seed 1, 200 evaluations, cost 0.00210445)"
tuned_on:
  - "configs/scenarios/iso8608_c.yaml --set road.filter.enabled=true"
command: "./build/bin/hil-tune --config configs/scenarios/iso8608_c.yaml --set road.filter.enabled=true --duration 8 --name best_iso --evals 200 --restarts 1 --seed 1 --threads 1 --log-level warn"
gains:
  lambda1: 31.6259
  lambda2: 27.6207
  lambda3: 3.29056
  eps_force: 11.7096
  phi_force: 0.0153005
  lambda4: 0.148482
  lambda5: 103.585
  eps_valve: 742342
  phi_valve: 451.146
metrics:
  - scenario: "configs/scenarios/iso8608_c.yaml --set road.filter.enabled=true"
    passive_rms_body_accel_mps2: 0.98661
    passive_rms_wk_body_accel_mps2: 0.57482
    rms_body_accel_mps2: 0.003533
    rms_wk_body_accel_mps2: 0.00080572
    peak_z_s_m: 1.223e-05
    max_susp_travel_m: 0.037859
    peak_f_a_n: 652.84
    time_at_force_limit_s: 0
    fraction_i_sv_clipped: 0
