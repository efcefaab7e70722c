# Gain preset written by `hil tune` (tools/tune). Load it from a scenario with
#   controller: {mode: fixed, gains_preset: best_iso_raw}
# or controller.gains_file: <path>. `gains:` keys in the scenario still override.
name: best_iso_raw
description: "fixed cascade gains tuned by hil tune (seed 1, 100 evaluations, cost 0.086552)"
tuned_on:
  - "configs/scenarios/iso8608_c.yaml"
command: "./build/bin/hil-tune --config configs/scenarios/iso8608_c.yaml --duration 8 --name best_iso_raw --evals 100 --seed 1 --threads 1 --log-level warn"
gains:
  lambda1: 19.9928
  lambda2: 11.3271
  lambda3: 9.93653
  eps_force: 7.24514
  phi_force: 0.299972
  lambda4: 0.0494558
  lambda5: 17.9512
  eps_valve: 336078
  phi_valve: 451.775
metrics:
  - scenario: "configs/scenarios/iso8608_c.yaml"
    passive_rms_body_accel_mps2: 1.0814
    passive_rms_wk_body_accel_mps2: 0.70808
    rms_body_accel_mps2: 0.067
    rms_wk_body_accel_mps2: 0.048706
    peak_z_s_m: 0.027302
    max_susp_travel_m: 0.065814
    peak_f_a_n: 1042.3
    time_at_force_limit_s: 0
    fraction_i_sv_clipped: 0.00295
