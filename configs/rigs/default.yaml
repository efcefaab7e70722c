# The rig of the README's main job: paper road 1 with this project's fixed
# gains, every process on this host, in LOCKSTEP: the plant advances step k+1
# only when the valve command for step k has arrived, so the run gives the
# same numbers as `hil sim --config configs/scenarios/paper_road1.yaml`, bit
# for bit, as fast as the five processes allow.
#
#   hil launch configs/rigs/default.yaml --out out/run.csv --metrics out/m.json
#
# hil launch starts each process as `<executable> --rig <this file> --name
# <key> [--set ...] <args>` (executables from the build's bin directory).
# Every process loads this file and its scenario the same way; `--set
# key=value` overrides a key here, `--set scenario.key=value` a scenario key.
# Unknown keys, wrong types and out-of-range values are errors naming the
# key and this file. Keys and defaults: common/rig/include/hil/rig/rig_config.h.
name: default
description: "paper road 1, fixed gains, plant + ingest + force + valve controllers + tuner, lockstep"
scenario: ../scenarios/paper_road1.yaml
mode: lockstep            # lockstep | realtime
domain_id: 0              # 0..232; tests use their own

# The participant of every process (hil::transport::ParticipantConfig, minus
# domain_id and name). `default` = Fast DDS built-ins: shared memory + UDPv4.
# Multi-host: transport: udp (+ interfaces / initial_peers /
# discovery_servers); XML profiles: profiles_file (relative to this file) +
# profile, e.g. ../../deploy/profiles/shm.xml / hil_shm; DDS Security:
# properties (dds.sec.auth.plugin: builtin.PKI-DH, ...).
transport:
  transport: default

timing:
  observers: 0            # passive readers every writer waits for (hil launch --out sets 1)
  match_timeout_s: 30     # start: how long each process waits for its peers
  command_timeout_s: 1.0  # lockstep: the plant's wait for command k; a timeout is a miss
  gains_timeout_s: 0.5    # lockstep, type1/type2: a controller's wait for the gains of k-1
  lease_s: 2.0            # liveliness lease (AUTOMATIC) of every topic
  depth: 8                # KEEP_LAST depth of the data topics
  observer_depth: 1024    # with observers: what the data topics' writers keep, so an observer's loss is repaired
  status_period_s: 0.5    # RigStatus + Health period of every process
  stall_timeout_s: 10     # hil launch stops the rig if the plant's cycles stop for this long (0: off)
  # frame_window: 2       # an input claiming a frame more than this beyond the expected one is rejected
                          # (default 2 in lockstep, 50 in realtime; timeouts and periods are at most 3600 s)
  wait_for: [ingest, force_controller, valve_controller, tuner]

# Per-topic QoS on top of the defaults (only the keys given change):
#   sensor_frame, plant_truth, road_sample, plant_state, force_demand,
#   valve_command: reliable, keep_last <timing.depth>, volatile, automatic
#     liveliness with lease <timing.lease_s>, deadline none in lockstep and
#     <realtime.deadline_periods> x period in realtime
#   gains: as above but transient_local and no deadline
#   rig_command: reliable, keep_last 16, volatile
#   rig_status: reliable, keep_last 16, transient_local
#   health: reliable, keep_last 16, volatile
#   every topic: heartbeat_period_s 0.1 (a sample lost in transport is sent
#     again within 0.1 s; Fast DDS's own default is 3 s)
# Keys: reliability, history, depth, durability, deadline_s, liveliness,
# lease_duration_s, data_sharing, heartbeat_period_s (hil/transport/qos.h).
qos: {}

safe_state:
  max_missed_commands: 10 # consecutive missed commands before the safe state
  safe_i_sv_m: 0.0        # valve command held first (0: spool centred, valve closed)
  hold_s: 0.5             # then the actuator is disabled: passive suspension, f_a -> 0
  resume_after: 3         # consecutive fresh commands that end the safe state

realtime:
  sched_fifo_priority: 0  # lockstep needs no real-time scheduling (1..99: SCHED_FIFO for the cyclic thread)
  # dds_thread_priority: -1  # Fast DDS's threads: -1 one below sched_fifo_priority, 0 normal, else below it
  cpu: -1
  mlockall: false
  deadline_periods: 5
  # cpu_budget: 0.8          # with SCHED_FIFO: a real-time thread that runs more than this share of
  # cpu_budget_window_s: 1.0 # a window [0.05..60 s] is demoted to SCHED_OTHER (0: no CPU watchdog)

processes:
  plant: {executable: hil-plant, role: plant, restart: never}
  ingest: {executable: hil-ingest, restart: never}
  force_controller: {executable: hil-force-controller, restart: never}
  valve_controller: {executable: hil-valve-controller, restart: never}
  tuner: {executable: hil-tuner, restart: never}
