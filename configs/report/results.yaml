# The results matrix behind docs/results.md: `hil report` runs every cell in
# process (hil::sim::Simulator, one instance per run, in parallel) and writes
# the page; `hil report --check` reruns it and fails if a number on the page
# is stale.
#
# Format (every key is checked; an unknown key is an error):
#   title, intro        page title and markdown under the generated header
#   figure_size         [width, height] of the figures in pixels (default [800, 500])
#   figure_terminal     gnuplot terminal of the figures: auto (pngcairo if available, else png),
#                       pngcairo (antialiased, ~8x larger files) or png
#   overrides           `--set` list applied to every case
#   metrics             metric columns of every table (short or full hil_metrics names:
#                       rms_body_accel or rms_body_accel_mps2); default: rms_body_accel,
#                       rms_wk_body_accel, peak_body_accel, peak_z_s, max_susp_travel,
#                       peak_tyre_load_ratio, peak_f_a, chattering_index, time_at_force_limit
#   ratios, reference   metrics also shown divided by the `reference` column's value on the same road
#   columns             the controller columns of every table: {label, overrides}
#   tables              each {title, description, roads: [{label, scenario, overrides, omit}],
#                       and optionally its own columns, metrics, ratios, reference, and
#                       figures: [{road, name, signals, columns, tmin, tmax}], and
#                       sweep_figure: {name, title, metric, x_label, x (one number per column
#                       but the reference), log_x, marks: [{label, x}]}: the metric's ratio to
#                       the reference against x, one line per road}
# A cell runs `hil sim --config <road's scenario>` with the overrides in this order:
# matrix-wide, road, column, then the command line's --set. Scenario paths are
# relative to this file. A road's `omit` lists columns not shown on that road
# (the reference column still runs for the ratios). Labels must not contain '|'.
#
# Adding a controller (e.g. the type-2 tuner once trained weights exist) is one
# entry under `columns`:
#   - label: type-2 DSMC
#     overrides: [controller.mode=type2, controller.tuner.weights=<name or path>]

title: Results

intro: |
  The cascade dynamic sliding-mode controller (DSMC) of the paper against the passive suspension and
  the ordinary SMC comparator, on the paper's two roads (as printed, and through the tyre-enveloping
  filter), a cosine bump and an ISO 8608 class C road, with the gains tuned online by the trained
  type-1 and type-2 fuzzy networks (`configs/tuners/`, trained by `hil train`). Every active column
  has the default valve (38 L/min at 70 bar, sized by the rule of docs/model.md) with the bypass and
  the saturation-aware blend, except **DSMC, small valve**: the 1 mm valve of earlier versions
  (5.4 L/min, 0.33 m/s of piston speed fully open). The valve-size table shows the ride against
  the valve's rating. Per-road best fixed gains (`hil tune`) are in `docs/control-results.md`; the
  tuner comparison with held-out cases is in `docs/tuner-results.md`.

figure_size: [800, 500]
# The figures are committed with the page and regenerated with it: the png
# terminal keeps each about 10 kB (pngcairo: ~80 kB).
figure_terminal: png

metrics: [rms_body_accel, rms_wk_body_accel, peak_body_accel, peak_z_s, max_susp_travel,
          peak_tyre_load_ratio, peak_f_a, chattering_index, time_at_force_limit]
ratios: [rms_body_accel, rms_wk_body_accel, peak_z_s]
reference: passive

columns:
  - label: passive
    overrides: [controller.mode=passive]
  - label: DSMC, paper gains
    overrides: [controller.mode=fixed, controller.gains_preset=paper]
  - label: DSMC, recommended gains
    overrides: [controller.mode=fixed, controller.gains_preset=recommended]
  - label: DSMC, small valve
    overrides: [controller.mode=fixed, controller.gains_preset=recommended, actuator.spool_stroke=1e-3]
  - label: ordinary SMC
    overrides: [controller.mode=fixed, controller.gains_preset=recommended, controller.valve_law=ordinary]
  - label: type-1 tuned
    overrides: [controller.mode=type1, controller.tuner.weights=type1_default]
  - label: type-2 tuned
    overrides: [controller.mode=type2, controller.tuner.weights=type2_default]

tables:
  - title: Roads
    description: |
      The paper's road 1 (eq. 38, figures 6-10) and road 2 (a 10 cm step, figures 11-15), each as
      printed (the wheel follows every jump) and through the tyre-enveloping filter; a 5 cm cosine
      bump; ISO 8608 class C at 72 km/h (20 s, seed 1).
    roads:
      - label: road 1, printed
        scenario: ../scenarios/paper_road1.yaml
      - label: road 1, tyre filter
        scenario: ../scenarios/paper_road1.yaml
        overrides: [road.filter.enabled=true]
      - label: road 2 step, printed
        scenario: ../scenarios/paper_road2_step.yaml
      - label: road 2 step, tyre filter
        scenario: ../scenarios/paper_road2_step.yaml
        overrides: [road.filter.enabled=true]
      - label: bump
        scenario: ../scenarios/bump.yaml
      - label: ISO 8608 C, 72 km/h
        scenario: ../scenarios/iso8608_c.yaml
    figures:
      - road: road 1, printed
        name: road1
        signals: [road, z_s, dz_s, ddz_s, i_sv, force]
      - road: road 2 step, printed
        name: road2_step
        signals: [road, z_s, dz_s, ddz_s, i_sv, force]

  - title: Valve size
    description: |
      The recommended fixed gains with the bypass and the blend, on valves of five catalogue ratings
      (L/min at 70 bar; with Table 1's γ/α the stroke is 0.184 mm per L/min): the 1 mm small valve
      (5.4 L/min), 10, 19, the default 38 (the sizing rule's choice) and 63 L/min. Ratios to passive.
    columns:
      - label: passive
        overrides: [controller.mode=passive]
      - label: 5.4 L/min (small valve)
        overrides: [controller.mode=fixed, actuator.spool_stroke=1e-3]
      - label: 10 L/min
        overrides: [controller.mode=fixed, actuator.valve.rated_flow_lpm=10]
      - label: 19 L/min
        overrides: [controller.mode=fixed, actuator.valve.rated_flow_lpm=19]
      - label: 38 L/min (default)
        overrides: [controller.mode=fixed, actuator.valve.rated_flow_lpm=38]
      - label: 63 L/min
        overrides: [controller.mode=fixed, actuator.valve.rated_flow_lpm=63]
    metrics: [rms_body_accel, rms_wk_body_accel, max_susp_travel, peak_f_a]
    ratios: [rms_body_accel, rms_wk_body_accel]
    sweep_figure:
      name: valve_size
      title: "Wk-weighted RMS body acceleration against the valve's rating"
      metric: rms_wk_body_accel
      x_label: "valve rating at 70 bar [L/min] (log scale)"
      x: [5.4, 10, 19, 38, 63]
      log_x: true
      marks:
        - {label: small valve, x: 5.4}
        - {label: default, x: 38}
    roads:
      - label: ISO 8608 C, 72 km/h
        scenario: ../scenarios/iso8608_c.yaml
      - label: ISO 8608 C, tyre filter
        scenario: ../scenarios/iso8608_c.yaml
        overrides: [road.filter.enabled=true]
      - label: road 1, tyre filter
        scenario: ../scenarios/paper_road1.yaml
        overrides: [road.filter.enabled=true]
      - label: road 2 step, tyre filter
        scenario: ../scenarios/paper_road2_step.yaml
        overrides: [road.filter.enabled=true]
      - label: bump
        scenario: ../scenarios/bump.yaml
      - label: road 1, printed
        scenario: ../scenarios/paper_road1.yaml
      - label: road 2 step, printed
        scenario: ../scenarios/paper_road2_step.yaml

  - title: Robustness to model error
    description: |
      The controllers' model of the plant off by ±20 % in the sprung mass m_s and the suspension
      stiffness k_s, and by ±50 % in the valve time constant τ (`controller.model_error.*` is the
      model's value over the plant's). The plant is unchanged, so passive is shown on the nominal
      rows only; the ratios of every row are to it.
    roads:
      - label: bump, nominal model
        scenario: ../scenarios/bump.yaml
      - label: bump, m_s +20 %
        scenario: ../scenarios/bump.yaml
        overrides: [controller.model_error.m_s=1.2]
        omit: [passive]
      - label: bump, m_s −20 %
        scenario: ../scenarios/bump.yaml
        overrides: [controller.model_error.m_s=0.8]
        omit: [passive]
      - label: bump, k_s +20 %
        scenario: ../scenarios/bump.yaml
        overrides: [controller.model_error.k_s=1.2]
        omit: [passive]
      - label: bump, k_s −20 %
        scenario: ../scenarios/bump.yaml
        overrides: [controller.model_error.k_s=0.8]
        omit: [passive]
      - label: bump, τ +50 %
        scenario: ../scenarios/bump.yaml
        overrides: [controller.model_error.tau=1.5]
        omit: [passive]
      - label: bump, τ −50 %
        scenario: ../scenarios/bump.yaml
        overrides: [controller.model_error.tau=0.5]
        omit: [passive]
      - label: ISO C, nominal model
        scenario: ../scenarios/iso8608_c.yaml
      - label: ISO C, m_s +20 %
        scenario: ../scenarios/iso8608_c.yaml
        overrides: [controller.model_error.m_s=1.2]
        omit: [passive]
      - label: ISO C, m_s −20 %
        scenario: ../scenarios/iso8608_c.yaml
        overrides: [controller.model_error.m_s=0.8]
        omit: [passive]
      - label: ISO C, k_s +20 %
        scenario: ../scenarios/iso8608_c.yaml
        overrides: [controller.model_error.k_s=1.2]
        omit: [passive]
      - label: ISO C, k_s −20 %
        scenario: ../scenarios/iso8608_c.yaml
        overrides: [controller.model_error.k_s=0.8]
        omit: [passive]
      - label: ISO C, τ +50 %
        scenario: ../scenarios/iso8608_c.yaml
        overrides: [controller.model_error.tau=1.5]
        omit: [passive]
      - label: ISO C, τ −50 %
        scenario: ../scenarios/iso8608_c.yaml
        overrides: [controller.model_error.tau=0.5]
        omit: [passive]

  - title: Best fixed gains per road
    description: |
      Each road with the fixed cascade gains `hil tune` found for it (Nelder–Mead over all nine
      gains, `configs/gains/best_*.yaml`, how each was made in `docs/control-results.md`): the best
      fixed-gain result this structure reached with the default valve. The printed paper roads use
      the gains tuned on their filtered versions.
    columns:
      - label: passive
        overrides: [controller.mode=passive]
      - label: DSMC, best fixed gains for the road
        overrides: [controller.mode=fixed]
    roads:
      - label: bump (best_bump)
        scenario: ../scenarios/bump.yaml
        overrides: [controller.gains_preset=best_bump]
      - label: ISO 8608 C, 72 km/h (best_iso_raw)
        scenario: ../scenarios/iso8608_c.yaml
        overrides: [controller.gains_preset=best_iso_raw]
      - label: ISO 8608 C, tyre filter (best_iso)
        scenario: ../scenarios/iso8608_c.yaml
        overrides: [road.filter.enabled=true, controller.gains_preset=best_iso]
      - label: road 1, tyre filter (best_road1_f)
        scenario: ../scenarios/paper_road1.yaml
        overrides: [road.filter.enabled=true, controller.gains_preset=best_road1_f]
      - label: road 1, printed (best_road1_f)
        scenario: ../scenarios/paper_road1.yaml
        overrides: [controller.gains_preset=best_road1_f]
      - label: road 2 step, tyre filter (best_road2_f)
        scenario: ../scenarios/paper_road2_step.yaml
        overrides: [road.filter.enabled=true, controller.gains_preset=best_road2_f]
      - label: road 2 step, printed (best_road2_f)
        scenario: ../scenarios/paper_road2_step.yaml
        overrides: [controller.gains_preset=best_road2_f]
