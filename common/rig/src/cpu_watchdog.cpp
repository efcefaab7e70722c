#include "hil/rig/cpu_watchdog.h"

#include <pthread.h>
#include <sched.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cerrno>

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace hil::rig {

namespace {

std::string policy_name(int policy) {
  switch (policy) {
    case SCHED_FIFO: return "SCHED_FIFO";
    case SCHED_RR: return "SCHED_RR";
    case SCHED_OTHER: return "SCHED_OTHER";
    default: return "policy " + std::to_string(policy);
  }
}

/// /proc/<pid>/task/<tid>/stat: comm in parentheses (it may hold spaces),
/// then fields from `state` (3) on; rt_priority is field 40, policy 41.
bool parse_stat(const std::string& text, ThreadCpu& t) {
  const auto open = text.find('(');
  const auto close = text.rfind(')');
  if (open == std::string::npos || close == std::string::npos || close < open) return false;
  t.name = text.substr(open + 1, close - open - 1);
  std::istringstream rest(text.substr(close + 1));
  std::string field;
  for (int i = 3; i <= 41 && rest >> field; ++i) {
    if (i == 40) t.priority = std::stoi(field);
    if (i == 41) {
      t.policy = std::stoi(field);
      return true;
    }
  }
  return false;
}

}  // namespace

bool is_realtime_policy(int policy) noexcept { return policy == SCHED_FIFO || policy == SCHED_RR; }

std::vector<Overrun> overruns(const std::vector<ThreadCpu>& before, const std::vector<ThreadCpu>& after,
                              std::uint64_t elapsed_ns, double max_share, pid_t skip) {
  std::vector<Overrun> out;
  if (elapsed_ns == 0) return out;
  std::map<pid_t, std::uint64_t> start;
  for (const auto& t : before) start[t.tid] = t.run_ns;
  for (const auto& t : after) {
    if (t.tid == skip || !is_realtime_policy(t.policy)) continue;
    const auto it = start.find(t.tid);
    if (it == start.end() || t.run_ns < it->second) continue;  // new, or a reused tid
    const double share = static_cast<double>(t.run_ns - it->second) / static_cast<double>(elapsed_ns);
    if (share > max_share) out.push_back({t, share});
  }
  return out;
}

std::vector<ThreadCpu> read_threads(pid_t pid) {
  std::vector<ThreadCpu> out;
  const std::filesystem::path task =
      pid == 0 ? std::filesystem::path("/proc/self/task") : std::filesystem::path("/proc") / std::to_string(pid) / "task";
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(task, ec)) {
    ThreadCpu t;
    try {
      t.tid = static_cast<pid_t>(std::stol(e.path().filename().string()));
      std::ifstream sched(e.path() / "schedstat");
      std::ifstream stat(e.path() / "stat");
      std::string stat_text;
      if (!(sched >> t.run_ns) || !std::getline(stat, stat_text) || !parse_stat(stat_text, t)) continue;
    } catch (const std::exception&) {
      continue;  // the thread ended while it was read
    }
    out.push_back(std::move(t));
  }
  return out;
}

std::string rt_throttling_text() {
  long runtime = 0;
  long period = 0;
  std::ifstream r("/proc/sys/kernel/sched_rt_runtime_us");
  std::ifstream p("/proc/sys/kernel/sched_rt_period_us");
  if (!(r >> runtime) || !(p >> period) || period <= 0) return "RT throttling: unknown (no /proc/sys/kernel/sched_rt_*)";
  if (runtime < 0) {
    return "RT throttling: off (kernel.sched_rt_runtime_us = -1): a real-time thread that spins keeps its CPU; "
           "the CPU watchdog is all that bounds it";
  }
  std::ostringstream s;
  s << "RT throttling: real-time threads get at most " << runtime << " of every " << period
    << " us of a CPU (kernel.sched_rt_runtime_us / sched_rt_period_us): the rest of the machine keeps "
    << 100.0 * static_cast<double>(period - runtime) / static_cast<double>(period) << " %";
  return s.str();
}

CpuWatchdog::CpuWatchdog(Options options) : options_(options) { thread_ = std::thread([this] { run(); }); }

CpuWatchdog::~CpuWatchdog() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

std::string CpuWatchdog::last_demotion() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return last_;
}

void CpuWatchdog::run() {
  pthread_setname_np(pthread_self(), "hil-cpu-watch");
  sched_param sp{};
  sp.sched_priority = options_.priority;
  realtime_.store(pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp) == 0, std::memory_order_relaxed);
  const auto self = static_cast<pid_t>(::syscall(SYS_gettid));
  const auto window = std::chrono::nanoseconds(static_cast<std::int64_t>(options_.window_s * 1e9));
  using Clock = std::chrono::steady_clock;
  std::vector<ThreadCpu> before = read_threads();
  auto t0 = Clock::now();
  std::unique_lock<std::mutex> lock(mutex_);
  while (!cv_.wait_for(lock, window, [this] { return stop_; })) {
    lock.unlock();
    std::vector<ThreadCpu> after = read_threads();
    const auto t1 = Clock::now();
    const auto elapsed = static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(t1 - t0).count());
    // Every real-time thread's share: the largest for the report, those over the budget demoted.
    for (const auto& o : overruns(before, after, elapsed, 0.0, self)) {
      if (o.share > max_share_.load(std::memory_order_relaxed)) max_share_.store(o.share, std::memory_order_relaxed);
      if (o.share <= options_.max_share) continue;
      sched_param normal{};
      const bool demoted = ::sched_setscheduler(o.thread.tid, SCHED_OTHER, &normal) == 0;
      const int error = errno;
      std::ostringstream what;
      what << "thread " << o.thread.tid << " '" << o.thread.name << "' ran " << static_cast<int>(o.share * 100 + 0.5)
           << " % of " << options_.window_s << " s at " << policy_name(o.thread.policy) << " "
           << o.thread.priority;
      if (demoted) {
        demotions_.fetch_add(1, std::memory_order_relaxed);
        spdlog::error("cpu watchdog: {} (budget {} %): demoted to SCHED_OTHER so it cannot starve the machine",
                      what.str(), static_cast<int>(options_.max_share * 100 + 0.5));
        std::lock_guard<std::mutex> g(mutex_);
        last_ = what.str();
      } else {
        spdlog::error("cpu watchdog: {}: demotion refused ({})", what.str(), std::strerror(error));
      }
    }
    before = std::move(after);
    t0 = t1;
    lock.lock();
  }
}

}  // namespace hil::rig
