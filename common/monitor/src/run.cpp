#include "hil/monitor/run.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <thread>

namespace hil::monitor {

RunResult run(Monitor& monitor, const RunOptions& ro, const std::atomic<bool>* stop) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  const auto period = std::chrono::duration<double>(ro.period_s > 0 ? ro.period_s : 1.0);
  const auto end = start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(ro.duration_s));
  auto next = start + std::chrono::duration_cast<Clock::duration>(period);
  Json snap;
  for (;;) {
    const auto now = Clock::now();
    const bool stopping = (stop != nullptr && stop->load()) || (ro.duration_s > 0 && now >= end);
    if (stopping) break;
    if (now >= next) {
      snap = monitor.tick();
      next += std::chrono::duration_cast<Clock::duration>(period);
      if (next < now) next = now + std::chrono::duration_cast<Clock::duration>(period);
      if (ro.on_snapshot) {
        if (!ro.fail_on.empty()) snap["thresholds"] = thresholds_json(ro.fail_on, snap);
        ro.on_snapshot(snap);
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  // The final snapshot: a last (possibly short) window, totals since the start.
  RunResult r;
  r.summary = monitor.tick();
  r.summary["final"] = true;
  if (!ro.fail_on.empty()) r.summary["thresholds"] = thresholds_json(ro.fail_on, r.summary);
  r.violations = evaluate(ro.fail_on, r.summary);
  r.exit_code = r.violations.empty() ? 0 : 1;
  if (ro.on_snapshot) ro.on_snapshot(r.summary);
  if (!ro.summary_out.empty()) write_summary(ro.summary_out, r.summary);
  return r;
}

RunResult run(const MonitorOptions& options, const RunOptions& ro, const std::atomic<bool>* stop) {
  Monitor m(options);
  return run(m, ro, stop);
}

void write_summary(const std::string& path, const Json& snapshot) {
  namespace fs = std::filesystem;
  const fs::path p(path);
  if (p.has_parent_path()) {
    std::error_code ec;
    fs::create_directories(p.parent_path(), ec);
  }
  const fs::path tmp = p.string() + ".tmp";
  {
    std::ofstream out(tmp);
    if (!out) throw std::runtime_error("hil monitor: cannot write " + tmp.string());
    out << snapshot.dump(2) << "\n";
    if (!out) throw std::runtime_error("hil monitor: write failed: " + tmp.string());
  }
  std::error_code ec;
  fs::rename(tmp, p, ec);
  if (ec) throw std::runtime_error("hil monitor: cannot rename " + tmp.string() + " to " + path + ": " + ec.message());
}

}  // namespace hil::monitor
