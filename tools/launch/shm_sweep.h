#pragma once
/// @file shm_sweep.h
/// What `hil launch` does about the files Fast DDS keeps in /dev/shm
/// (`fastrtps_*`, `sem.fastrtps_*`, `fast_datasharing_*`): a process that
/// shuts down cleanly removes its own; a killed one leaves them behind.
///
///  1. snapshot the Fast DDS names before the first child starts;
///  2. while children run, note the files each has mapped or open
///     (/proc/<pid>/maps and /proc/<pid>/fd);
///  3. after every child is gone (and the launcher's own participants are
///     deleted), remove every file that is new since the snapshot or was
///     used by a child, and that no other live process on the host maps or
///     holds open (so another rig running in parallel keeps its files; the
///     launcher itself still maps the segments of the children it talked
///     to, Fast DDS unmaps them only at exit, so its own maps do not count).
/// Not real-time.

#include <sys/types.h>

#include <set>
#include <string>
#include <vector>

namespace hil::launch {

class ShmSweep {
 public:
  explicit ShmSweep(std::string dir = "/dev/shm");

  /// Step 2 for one process.
  void note_process(pid_t pid);

  /// Step 3. @return the names removed
  std::vector<std::string> sweep();

  /// Fast DDS names in the directory now.
  std::vector<std::string> current() const;
  /// New Fast DDS names since the snapshot.
  std::vector<std::string> new_since_snapshot() const;

  /// Fast DDS files in `dir` that some other process on the host maps or holds open.
  static std::set<std::string> in_use(const std::string& dir = "/dev/shm");
  /// Fast DDS files of `dir` that process `pid` maps or holds open.
  static std::set<std::string> used_by(pid_t pid, const std::string& dir = "/dev/shm");

 private:
  std::string dir_;
  std::set<std::string> snapshot_;
  std::set<std::string> noted_;
};

}  // namespace hil::launch
