#pragma once
/// @file cpu_watchdog.h
/// A real-time process's guard against one of its own threads holding a
/// CPU (issue 20, case 11). A SCHED_FIFO thread that spins is never
/// preempted by anything of lower priority: on a real-time rig where the
/// cyclic thread and Fast DDS's threads run at SCHED_FIFO, one middleware
/// thread caught in a loop took a CPU for minutes and, with the cyclic
/// thread, starved every other process of the 2-core machine. Linux's RT
/// throttling (kernel.sched_rt_runtime_us, 950 ms of every 1 s by default)
/// leaves the rest of the machine 5 %, which is not enough to run a rig.
///
/// The watchdog is one thread at SCHED_FIFO 99 that sleeps a window
/// (realtime.cpu_budget_window_s), then reads every thread's CPU time
/// (/proc/self/task/<tid>/schedstat, ns) and scheduling policy: a thread
/// at a real-time policy that ran more than realtime.cpu_budget of the
/// window is demoted to SCHED_OTHER, where the kernel shares the CPU fairly,
/// and the demotion is counted (the process reports it, the run is
/// degraded). A rig thread that works normally uses a fraction of that:
/// the cyclic thread sleeps to its next period, a receive thread to its
/// next datagram.
///
/// overruns() is the rule, pure; read_threads() and CpuWatchdog do the I/O.

#include <sys/types.h>

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace hil::rig {

/// One thread's cumulative CPU time and scheduling, as /proc shows it.
struct ThreadCpu {
  pid_t tid = 0;
  std::uint64_t run_ns = 0;  ///< time spent on a CPU since the thread started
  int policy = 0;            ///< SCHED_OTHER, SCHED_FIFO, SCHED_RR, ...
  int priority = 0;          ///< real-time priority (0 for SCHED_OTHER)
  std::string name;          ///< comm
};

struct Overrun {
  ThreadCpu thread;   ///< as in the later sample
  double share = 0;   ///< CPU time in the window / the window's length
};

/// Threads present in both samples, at a real-time policy (SCHED_FIFO or
/// SCHED_RR) in `after`, whose CPU time grew by more than `max_share` x
/// `elapsed_ns`. `skip` (the watchdog's own thread) is never reported.
std::vector<Overrun> overruns(const std::vector<ThreadCpu>& before, const std::vector<ThreadCpu>& after,
                              std::uint64_t elapsed_ns, double max_share, pid_t skip = 0);

/// Every thread of process `pid` (0: this one). A thread that ends while it
/// is read is left out.
std::vector<ThreadCpu> read_threads(pid_t pid = 0);

/// Whether a real-time policy.
bool is_realtime_policy(int policy) noexcept;

/// kernel.sched_rt_runtime_us and sched_rt_period_us as a sentence for the
/// real-time report ("RT throttling: ... ").
std::string rt_throttling_text();

class CpuWatchdog {
 public:
  struct Options {
    double max_share = 0.8;  ///< realtime.cpu_budget
    double window_s = 1.0;   ///< realtime.cpu_budget_window_s
    int priority = 99;       ///< its own SCHED_FIFO priority (normal scheduling if refused)
  };
  explicit CpuWatchdog(Options options);
  ~CpuWatchdog();
  CpuWatchdog(const CpuWatchdog&) = delete;
  CpuWatchdog& operator=(const CpuWatchdog&) = delete;

  /// Threads demoted so far.
  std::uint64_t demotions() const noexcept { return demotions_.load(std::memory_order_relaxed); }
  /// The largest share of a window any real-time thread used [0..1], demoted or not.
  double max_share() const noexcept { return max_share_.load(std::memory_order_relaxed); }
  /// "thread 1234 'hil-plant' ran 97 % of 1 s at SCHED_FIFO 50", empty if none.
  std::string last_demotion() const;
  /// Whether the watchdog itself runs at SCHED_FIFO (it cannot preempt a
  /// spinning real-time thread otherwise).
  bool realtime() const noexcept { return realtime_.load(std::memory_order_relaxed); }

 private:
  void run();

  Options options_;
  std::atomic<std::uint64_t> demotions_{0};
  std::atomic<double> max_share_{0.0};
  std::atomic<bool> realtime_{false};
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  bool stop_ = false;
  std::string last_;
  std::thread thread_;
};

}  // namespace hil::rig
