#include "hil/rig/realtime.h"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <system_error>

namespace hil::rig {

ThreadPromotion set_other_threads_fifo(int priority) {
  ThreadPromotion out;
  const auto self = static_cast<pid_t>(::syscall(SYS_gettid));
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator("/proc/self/task", ec)) {
    pid_t tid = 0;
    try {
      tid = static_cast<pid_t>(std::stol(e.path().filename().string()));
    } catch (const std::exception&) {
      continue;
    }
    if (tid == self) continue;
    sched_param sp{};
    sp.sched_priority = priority;
    if (::sched_setscheduler(tid, SCHED_FIFO, &sp) == 0) {
      ++out.promoted;
    } else if (errno != ESRCH) {  // ESRCH: the thread ended meanwhile
      ++out.refused;
      if (out.error.empty()) out.error = std::strerror(errno);
    }
  }
  if (ec && out.error.empty()) {
    ++out.refused;
    out.error = "cannot list /proc/self/task: " + ec.message();
  }
  return out;
}

RealtimeReport apply_realtime(const RealtimeConfig& c, int cpu) {
  RealtimeReport r;
  if (const int dds = c.effective_dds_thread_priority(); dds > 0) {
    const ThreadPromotion t = set_other_threads_fifo(dds);
    if (t.promoted > 0) {
      r.applied.push_back("SCHED_FIFO priority " + std::to_string(dds) + " for the " + std::to_string(t.promoted) +
                          " other threads (Fast DDS's)");
    }
    if (t.refused > 0) {
      r.warnings.push_back("SCHED_FIFO priority " + std::to_string(dds) + " refused for " + std::to_string(t.refused) +
                           " thread(s) (" + t.error + "): Fast DDS's threads keep normal scheduling");
    }
  }
  if (c.sched_fifo_priority > 0) {
    sched_param sp{};
    sp.sched_priority = c.sched_fifo_priority;
    const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
    if (rc == 0) {
      r.fifo_applied = true;
      r.applied.push_back("SCHED_FIFO priority " + std::to_string(c.sched_fifo_priority));
    } else {
      r.warnings.push_back("SCHED_FIFO priority " + std::to_string(c.sched_fifo_priority) + " refused (" +
                           std::strerror(rc) +
                           "): needs CAP_SYS_NICE or an rtprio limit (ulimit -r, limits.conf) and RT "
                           "bandwidth for this cgroup; running with normal scheduling, timing is best effort");
    }
  }
  if (cpu >= 0) {
    const long ncpu = sysconf(_SC_NPROCESSORS_CONF);
    if (cpu >= CPU_SETSIZE || (ncpu > 0 && cpu >= ncpu)) {
      r.warnings.push_back("CPU " + std::to_string(cpu) + " does not exist (" + std::to_string(ncpu) +
                           " CPUs): not pinned");
    } else {
      cpu_set_t set;
      CPU_ZERO(&set);
      CPU_SET(static_cast<std::size_t>(cpu), &set);
      const int rc = pthread_setaffinity_np(pthread_self(), sizeof(set), &set);
      if (rc == 0) {
        r.affinity_applied = true;
        r.applied.push_back("pinned to CPU " + std::to_string(cpu));
      } else {
        r.warnings.push_back("pinning to CPU " + std::to_string(cpu) + " refused (" + std::strerror(rc) +
                             "; is it in this process's cpuset?): not pinned");
      }
    }
  }
  if (c.mlockall) {
    if (::mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
      r.mlock_applied = true;
      r.applied.push_back("memory locked (mlockall)");
    } else {
      const int e = errno;
      r.warnings.push_back(std::string("mlockall refused (") + std::strerror(e) +
                           "): needs CAP_IPC_LOCK or a memlock limit (ulimit -l) above the process size; "
                           "page faults may delay cycles");
    }
  }
  return r;
}

}  // namespace hil::rig
