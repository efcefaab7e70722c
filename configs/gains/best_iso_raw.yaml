# Gain preset written by `hil tune` (tools/tune). Load it from a scenario with
#   controller: {mode: fixed, gains_preset: best_iso_raw}
# or controller.gains_file: <path>. `gains:` keys in the scenario still override.
name: best_iso_raw
description: "fixed cascade gains tuned by hil tune (seed 1, 101 evaluations, cost 1.91302)"
tuned_on:
  - "configs/scenarios/iso8608_c.yaml"
command: "./build-tune/bin/hil-tune --config configs/scenarios/iso8608_c.yaml --duration 8 --name best_iso_raw --evals 100 --seed 1 --threads 1 --log-level warn"
gains:
  lambda1: 40.3861
  lambda2: 26.4417
  lambda3: 0.132717
  eps_force: 13.6504
  phi_force: 1.76943
  lambda4: 0.917923
  lambda5: 9.60995
  eps_valve: 177819
  phi_valve: 520.401
metrics:
  - scenario: "configs/scenarios/iso8608_c.yaml"
    passive_rms_body_accel_mps2: 1.0814
    passive_rms_wk_body_accel_mps2: 0.70808
    rms_body_accel_mps2: 2.0988
    rms_wk_body_accel_mps2: 1.8618
    peak_z_s_m: 0.056253
    max_susp_travel_m: 0.045355
    peak_f_a_n: 2849.7
    time_at_force_limit_s: 0
    fraction_i_sv_clipped: 0.41145
