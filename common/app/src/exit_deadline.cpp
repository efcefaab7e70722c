#include "hil/app/exit_deadline.h"

#include <unistd.h>

#include <spdlog/spdlog.h>

namespace hil::app {

ExitDeadline::ExitDeadline(std::chrono::milliseconds limit, int code, std::string what,
                           std::function<void()> before_exit) {
  thread_ = std::thread([this, limit, code, what = std::move(what), before_exit = std::move(before_exit)] {
    std::unique_lock<std::mutex> lock(mutex_);
    if (cv_.wait_for(lock, limit, [this] { return disarmed_; })) return;
    spdlog::error("{} did not finish within {} ms; exiting without it", what, limit.count());
    if (before_exit) before_exit();
    spdlog::default_logger()->flush();
    ::_exit(code);
  });
}

ExitDeadline::~ExitDeadline() { disarm(); }

void ExitDeadline::disarm() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    disarmed_ = true;
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

}  // namespace hil::app
