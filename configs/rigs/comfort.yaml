# The README's main job: the five rig processes in LOCKSTEP on the ISO 8608
# class C road at 72 km/h (configs/scenarios/iso8608_c.yaml, 20 s), the
# standard "average road" of ride-comfort work (ISO 8608, ISO 2631): a random
# road with content from hills to gravel, no discontinuity a real road does not
# have, unfiltered (the tyre filter would make it easier). The paper's own
# roads (and their printed jumps) are in docs/results.md.
#
#   hil launch configs/rigs/comfort.yaml --out out/run.csv --metrics out/m.json
#
# Every key not given here takes the defaults documented in
# configs/rigs/default.yaml (the paper road 1 rig the tests use).
name: comfort
description: "ISO 8608 class C at 72 km/h, fixed gains, plant + ingest + force + valve controllers + tuner, lockstep"
scenario: ../scenarios/iso8608_c.yaml
mode: lockstep
domain_id: 0
timing:
  wait_for: [ingest, force_controller, valve_controller, tuner]
processes:
  plant: {executable: hil-plant, role: plant, restart: never}
  ingest: {executable: hil-ingest, restart: never}
  force_controller: {executable: hil-force-controller, restart: never}
  valve_controller: {executable: hil-valve-controller, restart: never}
  tuner: {executable: hil-tuner, restart: never}
