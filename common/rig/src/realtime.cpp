#include "hil/rig/realtime.h"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace hil::rig {

RealtimeReport apply_realtime(const RealtimeConfig& c, int cpu) {
  RealtimeReport r;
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
