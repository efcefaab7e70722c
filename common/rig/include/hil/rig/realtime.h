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

/// Applies `config` to the calling thread (and mlockall to the process), and
/// config.effective_dds_thread_priority() to every other thread that exists
/// now: call it once every endpoint exists. Threads created later by those
/// threads inherit their policy (Linux: PTHREAD_INHERIT_SCHED by default).
/// @param cpu  the CPU to pin to (the process's override or config.cpu); -1: none
RealtimeReport apply_realtime(const RealtimeConfig& config, int cpu);

/// Outcome of set_other_threads_fifo().
struct ThreadPromotion {
  int promoted = 0;    ///< threads now SCHED_FIFO at the priority
  int refused = 0;     ///< threads that refused it (errno in `error`)
  std::string error;   ///< the first refusal, empty if none
};

/// SCHED_FIFO `priority` (1..99) for every thread of this process except the
/// calling one (/proc/self/task). Fast DDS 2.9.1 has no thread settings of
/// its own (they came in 2.10), so this is how its threads get real-time
/// scheduling: a sample crosses a receive thread before the cyclic thread
/// sees it, and a normal-priority hop there is where p99 latency goes.
ThreadPromotion set_other_threads_fifo(int priority);

}  // namespace hil::rig
