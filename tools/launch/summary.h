#pragma once
/// @file summary.h
/// The end of `hil launch`: from what the run left (the children's exits,
/// the observer's rows and reports, the /dev/shm sweep) the table printed at
/// the end, the metrics JSON (--metrics: `hil sim --metrics`'s, plus the
/// rig's supervision) and the verdict (verdict.h). No DDS, no process.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "observer.h"
#include "plan.h"
#include "run_phases.h"
#include "supervisor.h"
#include "verdict.h"

namespace hil::launch {

/// What the launcher's observer and the /dev/shm sweep report once every child is gone.
struct RunEnd {
  rig::CollectorCounts counts;
  metrics::RideSummary summary;
  std::map<std::string, ProcessReport> reports;         ///< each process's last RigStatus
  std::map<std::string, ProcessReport> reports_at_end;  ///< as they were at the plant's SHUTDOWN
  std::optional<LatencyStats> latency;
  double loop_wall_s = 0;
  std::uint64_t collector_safe_entries = 0;
  std::vector<std::string> shm_removed;  ///< Fast DDS files of killed children, removed
  std::vector<std::string> shm_left;     ///< files the children used, held by another live process
};

struct RunSummary {
  std::string text;                   ///< the summary table, ending in "result: ..."
  std::vector<std::string> failures;  ///< the outcome's, plus an incomplete lockstep run
  RunVerdict verdict;
  nlohmann::json metrics;             ///< the --metrics document
};

RunSummary summarize(const LaunchPlan& plan, const LaunchOptions& options, const std::vector<Child>& children,
                     const RunOutcome& outcome, const RunEnd& end);

}  // namespace hil::launch
