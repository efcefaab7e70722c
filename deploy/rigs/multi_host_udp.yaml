# The rig spread over SEVERAL hosts: UDPv4 only (no shared memory, no data
# sharing) and discovery through a Fast DDS discovery server instead of
# multicast. Every address is a setting with a loopback default, so the file
# runs as is on one host (and is tested that way):
#
#   hil launch deploy/rigs/multi_host_udp.yaml
#
# On real hosts (server on 10.0.0.5, this host 10.0.0.7):
#
#   --set transport.interfaces=[10.0.0.7]                 # this host's interface(s)
#   --set transport.discovery_servers=[10.0.0.5:11811]    # the server (entry i = server id i)
#
# The server (hil-discovery-server) listens where the clients look for it:
# transport.discovery_servers[0], so the address is written once. (Debian's
# fast-discovery-server cannot be used: Fast DDS 2.9.1 crashes in it on the
# rig types' TypeObjects; see tools/launch/discovery_server.cpp.)
#
# and start on each host only its processes, e.g. with the systemd units of
# deploy/systemd (hil-plant@multi_host_udp.service on the plant's host, ...),
# each with the same file and its own --set transport.interfaces. hil launch
# starts every process of the file on one host, the server first.
name: multi_host_udp
description: "paper road 1, fixed gains, five processes over UDPv4 with a discovery server"
scenario: ../../configs/scenarios/paper_road1.yaml
mode: lockstep
domain_id: 0

transport:
  transport: udp                        # UDPv4 only (use_builtin_transports = false)
  interfaces: [127.0.0.1]               # this host's interface(s) the rig uses
  discovery_servers: ["127.0.0.1:11811"]  # server id 0 (hil-discovery-server, below)

timing:
  observers: 0
  match_timeout_s: 30
  command_timeout_s: 1.0
  depth: 8
  status_period_s: 0.5

realtime:
  sched_fifo_priority: 0
  cpu: -1
  mlockall: false
  deadline_periods: 5

processes:
  discovery_server: {executable: hil-discovery-server, role: auxiliary, restart: on_failure, max_restarts: 3}
  plant: {executable: hil-plant, role: plant, restart: never}
  ingest: {executable: hil-ingest, restart: on_failure, max_restarts: 2}
  force_controller: {executable: hil-force-controller, restart: on_failure, max_restarts: 2}
  valve_controller: {executable: hil-valve-controller, restart: on_failure, max_restarts: 2}
  tuner: {executable: hil-tuner, restart: on_failure, max_restarts: 2}
