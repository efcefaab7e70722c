#pragma once
// An independent measurement of how long a real-time thread holds a CPU:
// a sampler thread (SCHED_FIFO 98 where allowed, so a spinning rig thread at
// 50 cannot keep it from sampling) reads every 50 ms, for each thread of the
// watched processes, its CPU time (/proc/<pid>/task/<tid>/schedstat) and
// policy (field 41 of .../stat). A thread "holds" its CPU over a sample
// interval when it is SCHED_FIFO/RR at the interval's end and ran at least
// 90 % of it; longest_hold() is the longest run of such intervals. Written
// apart from hil::rig::CpuWatchdog on purpose (it checks that one).

#include <pthread.h>
#include <sched.h>
#include <sys/types.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace hil::launch::test {

/// Whether this process may give a thread SCHED_FIFO (CAP_SYS_NICE or an rtprio limit).
inline bool fifo_allowed() {
  int rc = -1;
  std::thread t([&] {
    sched_param sp{};
    sp.sched_priority = 1;
    rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
  });
  t.join();
  return rc == 0;
}

class FifoHoldSampler {
 public:
  FifoHoldSampler() : thread_([this] { run(); }) {}
  ~FifoHoldSampler() { stop(); }
  FifoHoldSampler(const FifoHoldSampler&) = delete;
  FifoHoldSampler& operator=(const FifoHoldSampler&) = delete;

  void watch(pid_t pid) {
    std::lock_guard<std::mutex> lock(mutex_);
    pids_.push_back(pid);
  }
  void stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }
  /// Longest CPU hold at a real-time policy seen [s], and by which thread.
  double longest_hold_s() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return longest_s_;
  }
  std::string longest_holder() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return holder_;
  }
  /// CPU time [s] a thread of `pid` named `comm` ran while watched, the most of any such thread.
  double ran_s(pid_t pid, const std::string& comm) const {
    std::lock_guard<std::mutex> lock(mutex_);
    double best = 0;
    for (const auto& [key, t] : threads_) {
      if (key.first == pid && t.comm == comm) best = std::max(best, static_cast<double>(t.last_ns - t.first_ns) * 1e-9);
    }
    return best;
  }
  bool sampled_at_fifo() const { return fifo_; }

 private:
  struct Track {
    std::uint64_t first_ns = 0;
    std::uint64_t last_ns = 0;
    double hold_s = 0;  // current run of held intervals
    std::string comm;
  };

  static bool read_thread(const std::filesystem::path& dir, std::uint64_t& run_ns, int& policy, std::string& comm) {
    std::ifstream sched(dir / "schedstat");
    std::ifstream stat(dir / "stat");
    std::string text;
    if (!(sched >> run_ns) || !std::getline(stat, text)) return false;
    const auto open = text.find('(');
    const auto close = text.rfind(')');
    if (open == std::string::npos || close == std::string::npos) return false;
    comm = text.substr(open + 1, close - open - 1);
    std::istringstream rest(text.substr(close + 2));
    std::string f;
    for (int field = 3; rest >> f; ++field) {
      if (field == 41) {
        policy = std::stoi(f);
        return true;
      }
    }
    return false;
  }

  void run() {
    sched_param sp{};
    sp.sched_priority = 98;
    fifo_ = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp) == 0;
    using Clock = std::chrono::steady_clock;
    auto last = Clock::now();
    while (!stop_) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      const auto now = Clock::now();
      const double dt = std::chrono::duration<double>(now - last).count();
      last = now;
      std::vector<pid_t> pids;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        pids = pids_;
      }
      for (const pid_t pid : pids) {
        std::error_code ec;
        for (const auto& e : std::filesystem::directory_iterator("/proc/" + std::to_string(pid) + "/task", ec)) {
          std::uint64_t run_ns = 0;
          int policy = 0;
          std::string comm;
          pid_t tid = 0;
          try {
            tid = static_cast<pid_t>(std::stol(e.path().filename().string()));
            if (!read_thread(e.path(), run_ns, policy, comm)) continue;
          } catch (const std::exception&) {
            continue;
          }
          std::lock_guard<std::mutex> lock(mutex_);
          auto [it, fresh] = threads_.try_emplace({pid, tid});
          Track& t = it->second;
          if (fresh) {
            t.first_ns = t.last_ns = run_ns;
            t.comm = comm;
            continue;
          }
          const double ran = static_cast<double>(run_ns - t.last_ns) * 1e-9;
          t.last_ns = run_ns;
          const bool rt = policy == SCHED_FIFO || policy == SCHED_RR;
          t.hold_s = (rt && ran >= 0.9 * dt) ? t.hold_s + dt : 0.0;
          if (t.hold_s > longest_s_) {
            longest_s_ = t.hold_s;
            holder_ = "thread " + std::to_string(tid) + " '" + comm + "' of pid " + std::to_string(pid);
          }
        }
      }
    }
  }

  mutable std::mutex mutex_;
  std::vector<pid_t> pids_;
  std::map<std::pair<pid_t, pid_t>, Track> threads_;
  double longest_s_ = 0;
  std::string holder_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> fifo_{false};
  std::thread thread_;
};

}  // namespace hil::launch::test
