#pragma once
/// @file supervisor.h
/// The child processes of `hil launch`: fork/exec each in its own process
/// group, forward its stdout/stderr line by line with a "[name] " prefix,
/// reap it, restart it, stop it (SIGTERM to its group, SIGKILL after a
/// grace period). One thread uses a Supervisor. Not real-time.

#include <sys/types.h>

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "hil/rig/rig_config.h"

namespace hil::launch {

struct ChildSpec {
  std::string name;               ///< the key under `processes:`
  std::string path;               ///< resolved executable
  std::vector<std::string> args;  ///< after argv[0]
  rig::RestartPolicy restart = rig::RestartPolicy::never;
  int max_restarts = 0;
  /// What it is to the run (rig_config.h): whether it ends on its own (the
  /// run ends when every such process is done; the others are stopped after
  /// them) and whether it is outside the loop (its failure degrades the run
  /// instead of stopping it).
  rig::ProcessRole role = rig::ProcessRole::loop;
};

/// How a child's last run ended.
struct ExitInfo {
  int code = 0;           ///< exit code (when !signaled)
  int signal = 0;         ///< terminating signal (when signaled)
  bool signaled = false;
  bool ok() const noexcept { return !signaled && code == 0; }
  std::string text() const;  ///< "exit 0", "exit 3", "signal 9 (Killed)"
};

struct Child {
  ChildSpec spec;
  pid_t pid = -1;           ///< running process (its group id too); -1 when not running
  int restarts = 0;         ///< restarts done
  int starts = 0;
  std::optional<ExitInfo> last_exit;
  bool term_sent = false;   ///< SIGTERM sent by the launcher (this run)
  bool kill_sent = false;   ///< SIGKILL sent (did not stop within the grace period)
  bool stopped_by_launcher = false;  ///< the last run ended after the launcher's SIGTERM/SIGKILL
  bool done = false;        ///< will not run again (exited and not to be restarted)
  std::chrono::steady_clock::time_point started_at{};
  // output forwarding
  int out_fd = -1;
  int err_fd = -1;
  std::string out_buf;
  std::string err_buf;
  bool running() const noexcept { return pid > 0; }
};

struct ExitEvent {
  std::size_t index;
  ExitInfo info;
};

class Supervisor {
 public:
  /// @param prefix_width  the "[name]" prefixes are padded to this width
  explicit Supervisor(std::vector<ChildSpec> specs);
  ~Supervisor();
  Supervisor(const Supervisor&) = delete;
  Supervisor& operator=(const Supervisor&) = delete;

  /// Starts child `i` (again). @throws std::runtime_error if fork/pipe fails
  void start(std::size_t i);

  /// Forwards output for up to `timeout` (returns early on a signal) and
  /// reaps every child that exited. @return the exits seen
  std::vector<ExitEvent> poll(std::chrono::milliseconds timeout);

  /// SIGTERM to the process group of every running child (once each).
  void terminate_all();
  void terminate(std::size_t i);
  /// SIGKILL to the process group of every running child.
  void kill_all();

  bool any_running() const noexcept;
  /// A running child that ends on its own (not a monitor or auxiliary).
  bool any_service_running() const noexcept;
  std::vector<Child>& children() noexcept { return children_; }
  const std::vector<Child>& children() const noexcept { return children_; }
  /// PIDs of the running children.
  std::vector<pid_t> pids() const;

  /// Writes one launcher line to stdout (not interleaved with children's lines).
  static void print_line(const std::string& line);

 private:
  void forward(Child& c, int& fd, std::string& buf, int dest, bool eof_flush);
  void drain(Child& c);
  void close_pipes(Child& c);

  std::vector<Child> children_;
  std::size_t prefix_width_ = 0;
};

}  // namespace hil::launch
