#pragma once
/// @file exit_deadline.h
/// A bound on how long a process's teardown may take. Fast DDS 2.9.1 can
/// hang deleting a DataWriter that a reader never acknowledged: the
/// participant's event thread loops in the periodic heartbeat
/// (StatefulWriter::send_heartbeat_to_all_readers -> add_gaps_for_holes_in_history_)
/// holding the writer's mutex, and the deleting thread waits on it forever
/// (RTPSWriter::deinit -> release_change); SIGTERM cannot end it. Everything
/// the process owed the rig is done by then (final status, receipts), so
/// past the deadline the process logs why and ends with _exit(code); the
/// launcher sweeps the /dev/shm files it leaves (hil::transport::ShmSweep).

#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

namespace hil::app {

class ExitDeadline {
 public:
  /// Unless disarm() (or the destructor) comes within `limit`, logs `what`
  /// as an error, runs `before_exit` (the caller's cleanup, e.g. its own
  /// /dev/shm files), flushes the logs and ends the process with _exit(code).
  ExitDeadline(std::chrono::milliseconds limit, int code, std::string what, std::function<void()> before_exit = {});
  ~ExitDeadline();
  ExitDeadline(const ExitDeadline&) = delete;
  ExitDeadline& operator=(const ExitDeadline&) = delete;

  void disarm();

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  bool disarmed_ = false;
  std::thread thread_;
};

}  // namespace hil::app
