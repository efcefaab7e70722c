# The same rig in REAL-TIME mode: the plant steps on an absolute
# CLOCK_MONOTONIC schedule at the scenario's rate (1 kHz), applies the newest
# valve command at each tick (zero-order hold; one that does not answer the
# previous frame is a miss), and goes to its safe state after
# safe_state.max_missed_commands consecutive misses. The controllers are
# event-driven. The data topics carry a QoS deadline of deadline_periods x
# the period: a late sample is a counted, logged deadline miss in every
# process's Health.
#
#   hil launch configs/rigs/realtime.yaml
#
# When every command arrives within its period the run equals `hil sim` with
# the same scenario; where SCHED_FIFO or mlockall are refused (no
# CAP_SYS_NICE / CAP_IPC_LOCK, no rtprio limit) each process says so and runs
# on best effort.
name: realtime
description: "paper road 1, fixed gains, five processes, real time at 1 kHz"
scenario: ../scenarios/paper_road1.yaml
mode: realtime
domain_id: 1

transport:
  transport: default      # shared memory + UDPv4

timing:
  observers: 0
  match_timeout_s: 30
  lease_s: 1.0
  depth: 8
  status_period_s: 0.5

qos: {}

safe_state:
  max_missed_commands: 20 # 20 ms without a fresh command at 1 kHz
  safe_i_sv_m: 0.0
  hold_s: 0.5
  resume_after: 5

realtime:
  sched_fifo_priority: 50 # the cyclic thread of every process
  dds_thread_priority: -1 # Fast DDS's threads of every process (-1: one below sched_fifo_priority; 0: normal)
  cpu: -1                 # per process below
  mlockall: true
  deadline_periods: 5     # 5 ms at 1 kHz
  cpu_budget: 0.8         # CPU watchdog: a real-time thread running > 80 % of a window is demoted
  cpu_budget_window_s: 1.0

processes:
  plant: {executable: hil-plant, role: plant, restart: never, cpu: 1}
  ingest: {executable: hil-ingest, restart: on_failure, max_restarts: 3}
  force_controller: {executable: hil-force-controller, restart: on_failure, max_restarts: 3}
  valve_controller: {executable: hil-valve-controller, restart: on_failure, max_restarts: 3}
  tuner: {executable: hil-tuner, restart: on_failure, max_restarts: 3}
