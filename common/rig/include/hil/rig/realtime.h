#pragma once
/// @file realtime.h
/// Real-time set-up of a service's cyclic thread: SCHED_FIFO priority, CPU
/// affinity, mlockall. Each is applied only when configured; a refusal (no
/// CAP_SYS_NICE / rtprio limit, a CPU not in the process's set, no
/// CAP_IPC_LOCK / memlock limit) is reported, never fatal: the service runs
/// on best effort and says so.

#include <string>
#include <vector>

#include "hil/rig/rig_config.h"

namespace hil::rig {

struct RealtimeReport {
  bool fifo_applied = false;
  bool affinity_applied = false;
  bool mlock_applied = false;
  std::vector<std::string> applied;   ///< what took effect, one line each
  std::vector<std::string> warnings;  ///< what was refused and why
};

/// Applies `config` to the calling thread (and mlockall to the process).
/// @param cpu  the CPU to pin to (the process's override or config.cpu); -1: none
RealtimeReport apply_realtime(const RealtimeConfig& config, int cpu);

}  // namespace hil::rig
