# Every process of the rig on ONE host, with the transport set up for it:
# the shared-memory profile of deploy/profiles/shm.xml (shared memory and
# data sharing for user data, UDP on 127.0.0.1 only, 100 ms heartbeats so a
# lost notification is repaired quickly; nothing leaves the host). Lockstep
# by default (--set mode=realtime for a real-time run).
#
#   hil launch deploy/rigs/single_host.yaml --out out/run.csv --metrics out/m.json
#
# The same processes as configs/rigs/default.yaml; see that file for every key.
name: single_host
description: "paper road 1, fixed gains, five processes on one host over shared memory"
scenario: ../../configs/scenarios/paper_road1.yaml
mode: lockstep
domain_id: 0

transport:
  profiles_file: ../profiles/shm.xml
  profile: hil_shm

timing:
  observers: 0
  match_timeout_s: 30
  command_timeout_s: 1.0
  depth: 8
  status_period_s: 0.5

realtime:
  sched_fifo_priority: 0  # --set realtime.sched_fifo_priority=50 with mode=realtime (needs CAP_SYS_NICE)
  cpu: -1
  mlockall: false
  deadline_periods: 5

processes:
  plant: {executable: hil-plant, role: plant, restart: never}
  ingest: {executable: hil-ingest, restart: on_failure, max_restarts: 2}
  force_controller: {executable: hil-force-controller, restart: on_failure, max_restarts: 2}
  valve_controller: {executable: hil-valve-controller, restart: on_failure, max_restarts: 2}
  tuner: {executable: hil-tuner, restart: on_failure, max_restarts: 2}
