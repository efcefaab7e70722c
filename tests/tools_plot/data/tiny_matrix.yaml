# A tiny matrix for tests/tools_plot: two roads x two controllers. The tests
# run it with --set duration=0.5, so the bump starts at 0.1 s here.
title: Tiny results
ratios: [rms_body_accel, peak_z_s]
reference: passive
columns:
  - label: passive
    overrides: [controller.mode=passive]
  - label: DSMC paper
    overrides: [controller.mode=fixed, controller.gains_preset=paper]
tables:
  - title: Tiny table
    description: Two roads, two controllers.
    roads:
      - label: bump
        scenario: ../../../configs/scenarios/bump.yaml
        overrides: [road.start_s=0.1]
      - label: road 1, tyre filter
        scenario: ../../../configs/scenarios/paper_road1.yaml
        overrides: [road.filter.enabled=true]
    figures:
      - road: bump
        name: tiny_bump
        signals: [z_s, i_sv]
  - title: Second table
    columns:
      - label: passive
        overrides: [controller.mode=passive]
      - label: ordinary SMC
        overrides: [controller.mode=fixed, controller.valve_law=ordinary]
    roads:
      - label: step
        scenario: ../../../configs/scenarios/paper_road2_step.yaml
        overrides: [road.start_s=0.1]
      - label: step, tau +50 %
        scenario: ../../../configs/scenarios/paper_road2_step.yaml
        overrides: [road.start_s=0.1, controller.model_error.tau=1.5]
        omit: [passive]
