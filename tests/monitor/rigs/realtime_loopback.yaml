# The real-time rig of configs/rigs/realtime.yaml for tests/monitor and
# bench/monitor: loopback only (shared memory + UDPv4 on 127.0.0.1 with
# unicast discovery), its own domain per test (--set domain_id=N), no
# SCHED_FIFO / mlockall (the machine is shared with builds), Health four times
# a second, and a deadline of 50 periods (the delay test raises it to 150
# with --set, so that a healthy rig keeps it even beside parallel tests on a
# loaded 2-core machine while a valve controller 250 ms late does not).
name: realtime_loopback
description: "paper road 1, fixed gains, five processes, real time at 1 kHz, loopback, for the monitor's tests"
scenario: ../../../configs/scenarios/paper_road1.yaml
mode: realtime
domain_id: 170

transport:
  transport: default
  interfaces: [127.0.0.1]
  initial_peers: [127.0.0.1]

timing:
  observers: 0
  match_timeout_s: 30
  lease_s: 1.0
  depth: 8
  status_period_s: 0.25
  wait_for: [ingest, force_controller, valve_controller, tuner]

qos: {}

safe_state:
  max_missed_commands: 20
  safe_i_sv_m: 0.0
  hold_s: 0.5
  resume_after: 5

realtime:
  sched_fifo_priority: 0
  cpu: -1
  mlockall: false
  deadline_periods: 50

processes:
  plant: {executable: hil-plant, role: plant, restart: never}
  ingest: {executable: hil-ingest, restart: never}
  force_controller: {executable: hil-force-controller, restart: never}
  valve_controller: {executable: hil-valve-controller, restart: never}
  tuner: {executable: hil-tuner, restart: never}
