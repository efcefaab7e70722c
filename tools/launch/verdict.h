#pragma once
/// @file verdict.h
/// The result of a rig run, derived from what happened (no DDS, no I/O):
///
///   interrupted   stopped by a signal                               exit 128 + N
///   failed        a process failed or did not stop, a lockstep run  exit 1
///                 is incomplete, the run CSV could not be written
///   degraded      it ran to the end, but not as configured: a       exit 3
///                 process restarted, the plant's safe state was
///                 entered, processes rejected input samples (forged,
///                 non-finite, a foreign writer, frames out of the
///                 window), frames of a real-time run have no row,
///                 an observer (recorder, monitor) failed
///   ok            none of these                                     exit 0
///
/// Precedence top to bottom. Every reason is listed, so a degraded run says why.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace hil::launch {

struct RunFacts {
  bool interrupted = false;
  int stop_signal = 0;
  std::vector<std::string> failures;       ///< what made the run fail, each a sentence
  int restarts = 0;                        ///< process restarts, all processes
  std::uint64_t safe_state_entries = 0;
  std::uint64_t rejected_inputs = 0;       ///< input samples the processes rejected
  std::uint64_t incomplete_rows = 0;       ///< frames without a complete row (real time)
  std::vector<std::string> observer_failures;  ///< observers (recorder, monitor) that failed; the rig ran on
  std::vector<std::string> cpu_demotions;      ///< per process whose CPU watchdog demoted a thread, a sentence
};

enum class RunResult { ok, degraded, failed, interrupted };
std::string_view to_string(RunResult r) noexcept;

/// The documented exit code of a degraded run.
inline constexpr int kDegradedExitCode = 3;

struct RunVerdict {
  RunResult result = RunResult::ok;
  int exit_code = 0;
  std::vector<std::string> reasons;  ///< failures, or what degraded the run
};

RunVerdict judge_run(const RunFacts& facts);

}  // namespace hil::launch
