#pragma once
/// @file shm_sweep.h
/// Cleaning up after killed processes: the files Fast DDS keeps in /dev/shm
/// (`fastrtps_*`, `sem.fastrtps_*`, `fast_datasharing_*`) are removed by a
/// process that shuts down cleanly; a killed one leaves them behind. Whoever
/// starts rig processes (`hil launch`, the multi-process tests) does this:
///
///  1. snapshot the Fast DDS names before the first child starts;
///  2. while children run, note the files each has mapped or open
///     (/proc/<pid>/maps and /proc/<pid>/fd);
///  3. after every child is gone (and the launcher's own participants are
///     deleted), remove the files of every *family* (below) that a child
///     used, or that is new since the snapshot and belongs to this rig's
///     domain, and that no other live process on the host maps or holds open.
///
/// A family is what Fast DDS keeps for one segment or port, and goes as a
/// whole or not at all: `fastrtps_<x>`, `fastrtps_<x>_el` (held open and
/// flock()ed by its owner), `fastrtps_<x>_sl`, `sem.fastrtps_<x>_mutex`
/// (a named semaphore, mapped only while a port is being opened or closed:
/// removing it under a live port breaks the port's mutual exclusion and
/// makes Fast DDS re-create the port, so a live reader silently stops
/// receiving). A family with a member in use is alive. Port families
/// (`fastrtps_port<N>`) are attributed to a domain by their port number
/// (7400 + 250 x domain ...), so another rig's ports, in use or not, are
/// never touched. The sweeping process itself may still map the segments of
/// the children it talked to (Fast DDS unmaps them only at exit): its own
/// maps do not count, so it must have deleted its participants first.
/// Not real-time.

#include <sys/types.h>

#include <cstdint>
#include <set>
#include <string>
#include <vector>

namespace hil::transport {

class ShmSweep {
 public:
  /// @param domain  the rig's DDS domain (its port files are this sweep's)
  explicit ShmSweep(std::uint32_t domain, std::string dir = "/dev/shm");

  /// The family of a Fast DDS file name ("sem.fastrtps_port7410_mutex" -> "fastrtps_port7410").
  static std::string family_of(const std::string& name);
  /// The DDS port of a port family ("fastrtps_port7410" -> 7410), or -1.
  static long port_of_family(const std::string& family);

  /// A process that sweeps while it still has participants of its own (a
  /// test, a benchmark) counts its own maps as in use: call with true.
  void set_own_process_counts(bool counts) { own_process_counts_ = counts; }

  /// Step 2 for one process.
  void note_process(pid_t pid);

  /// Step 3. @return the names removed
  std::vector<std::string> sweep();

  /// Fast DDS names in the directory now.
  std::vector<std::string> current() const;
  /// New Fast DDS names since the snapshot.
  std::vector<std::string> new_since_snapshot() const;
  /// Files of the families the children used that are still there.
  std::vector<std::string> left_by_children() const;

  /// Fast DDS files in `dir` that some other process on the host (or, with
  /// `include_self`, any process) maps or holds open.
  static std::set<std::string> in_use(const std::string& dir = "/dev/shm", bool include_self = false);
  /// Fast DDS files of `dir` that process `pid` maps or holds open.
  static std::set<std::string> used_by(pid_t pid, const std::string& dir = "/dev/shm");

  /// For a process that must end without deleting its participants
  /// (hil::app::ExitDeadline): removes the families it owns, those whose
  /// `_el` lock file it holds open (/proc/self/fd), as Fast DDS would have
  /// at deletion; another process's families it maps are left alone.
  /// @return the names removed
  static std::vector<std::string> remove_own_families(const std::string& dir = "/dev/shm");

  /// For a process leaving the domain, after it deleted its participants:
  /// removes this domain's port families that no other live process maps
  /// or holds open. Fast DDS removes a port's files when its last user
  /// closes it, and a process that had to end without deleting its
  /// participants (hil::app::ExitDeadline) never closes the ports it wrote
  /// to, so without this they outlive everyone. Fails closed: nothing is
  /// removed unless every other process's open files can be read (another
  /// user's, as non-root, cannot), nor a family with a file changed in the
  /// last 2 s (a process joining). A process in another PID namespace that
  /// shares /dev/shm is not seen (as for sweep()). @return the names removed
  std::vector<std::string> remove_dead_ports() const;

 private:
  bool in_domain(const std::string& family) const;

  std::uint32_t domain_;
  std::string dir_;
  std::set<std::string> snapshot_;
  std::set<std::string> noted_;
  bool own_process_counts_ = false;
};

}  // namespace hil::transport
