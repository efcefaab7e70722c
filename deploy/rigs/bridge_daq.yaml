# The default rig with the plant process replaced by the hardware path: a
# data-acquisition unit (here hil-daq-standin, which runs the simulated plant
# behind the DAQ's UDP protocol, deploy/daq-protocol.md) and hil-bridge, which
# takes the plant's place on the DDS side. Nothing else changes: ingest, the
# controllers and the tuner cannot tell the difference, and in lockstep the
# run equals the plain rig's (configs/rigs/default.yaml) and `hil sim`'s bit
# for bit.
#
#   hil launch deploy/rigs/bridge_daq.yaml --out out/bridge_run.csv --metrics out/bridge_metrics.json
#
# For real hardware: drop the `daq` process, and give the bridge the unit's
# address (--daq) and the host address the unit sends to (--listen).
# The UDP ports (66xx) sit below the DDS port range (7400 + 250 x domain ...).
name: bridge_daq
description: "paper road 1, fixed gains; DAQ stand-in + UDP bridge in place of the plant, lockstep"
scenario: ../../configs/scenarios/paper_road1.yaml
mode: lockstep
domain_id: 0

transport:
  transport: default

timing:
  observers: 0
  match_timeout_s: 30
  command_timeout_s: 1.0
  gains_timeout_s: 0.5
  lease_s: 2.0
  depth: 8
  status_period_s: 0.5
  wait_for: [ingest, force_controller, valve_controller, tuner]  # the bridge starts the DAQ when these are ready

safe_state:
  max_missed_commands: 10
  safe_i_sv_m: 0.0
  hold_s: 0.5
  resume_after: 3

realtime:
  sched_fifo_priority: 0
  cpu: -1
  mlockall: false
  deadline_periods: 5

processes:
  # The unit first: it waits for CONTROL start from the bridge.
  daq: {executable: hil-daq-standin, args: [--listen, "127.0.0.1:6600", --host, "127.0.0.1:6601"], restart: never}
  bridge: {executable: hil-bridge, role: plant, args: [--listen, "127.0.0.1:6601", --daq, "127.0.0.1:6600"], restart: never}
  ingest: {executable: hil-ingest, restart: never}
  force_controller: {executable: hil-force-controller, restart: never}
  valve_controller: {executable: hil-valve-controller, restart: never}
  tuner: {executable: hil-tuner, restart: never}
