#include "verdict.h"

namespace hil::launch {

std::string_view to_string(RunResult r) noexcept {
  switch (r) {
    case RunResult::ok: return "ok";
    case RunResult::degraded: return "degraded";
    case RunResult::failed: return "failed";
    case RunResult::interrupted: return "interrupted";
  }
  return "?";
}

RunVerdict judge_run(const RunFacts& f) {
  RunVerdict v;
  if (f.interrupted) {
    v.result = RunResult::interrupted;
    v.exit_code = 128 + f.stop_signal;
    v.reasons = f.failures;
    return v;
  }
  if (!f.failures.empty()) {
    v.result = RunResult::failed;
    v.exit_code = 1;
    v.reasons = f.failures;
    return v;
  }
  if (f.restarts > 0) v.reasons.push_back(std::to_string(f.restarts) + " process restart(s)");
  if (f.safe_state_entries > 0) {
    v.reasons.push_back("the plant entered its safe state " + std::to_string(f.safe_state_entries) + " time(s)");
  }
  if (f.rejected_inputs > 0) {
    v.reasons.push_back(std::to_string(f.rejected_inputs) +
                        " input sample(s) rejected (forged, non-finite, out of range or window, or a foreign writer)");
  }
  for (const auto& o : f.observer_failures) v.reasons.push_back(o);
  for (const auto& c : f.cpu_demotions) v.reasons.push_back(c);
  if (f.incomplete_rows > 0) {
    v.reasons.push_back(std::to_string(f.incomplete_rows) + " frame(s) without a complete row");
  }
  if (!v.reasons.empty()) {
    v.result = RunResult::degraded;
    v.exit_code = kDegradedExitCode;
  }
  return v;
}

}  // namespace hil::launch
