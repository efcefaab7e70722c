// The launcher's run verdict (tools/launch/verdict.h) over every combination
// of what can happen, against the documented precedence written out here.
#include <gtest/gtest.h>

#include <csignal>
#include <string>

#include "verdict.h"

namespace hil::launch {
namespace {

TEST(RunVerdict, EveryCombinationFollowsTheDocumentedPrecedence) {
  int checked = 0;
  for (int mask = 0; mask < 256; ++mask) {
    RunFacts f;
    f.interrupted = mask & 1;
    f.stop_signal = SIGINT;
    if (mask & 2) f.failures = {"process 'ingest' failed (exit 2)"};
    f.restarts = (mask & 4) ? 2 : 0;
    f.safe_state_entries = (mask & 8) ? 1 : 0;
    f.rejected_inputs = (mask & 16) ? 7 : 0;
    f.incomplete_rows = (mask & 32) ? 12 : 0;
    if (mask & 64) f.observer_failures = {"observer process 'recorder' failed (signal 9)"};
    if (mask & 128) f.cpu_demotions = {"process 'plant': the CPU watchdog demoted 1 thread(s)"};
    const RunVerdict v = judge_run(f);
    if (f.interrupted) {
      EXPECT_EQ(v.result, RunResult::interrupted) << mask;
      EXPECT_EQ(v.exit_code, 128 + SIGINT) << mask;
    } else if (!f.failures.empty()) {
      EXPECT_EQ(v.result, RunResult::failed) << mask;
      EXPECT_EQ(v.exit_code, 1) << mask;
      EXPECT_EQ(v.reasons, f.failures) << mask;
    } else if (mask & (4 | 8 | 16 | 32 | 64 | 128)) {
      EXPECT_EQ(v.result, RunResult::degraded) << mask;
      EXPECT_EQ(v.exit_code, kDegradedExitCode) << mask;
      // One reason per cause, each naming its count.
      const std::size_t causes = ((mask & 4) != 0) + ((mask & 8) != 0) + ((mask & 16) != 0) + ((mask & 32) != 0) +
                                  ((mask & 64) != 0) + ((mask & 128) != 0);
      ASSERT_EQ(v.reasons.size(), causes) << mask;
      std::string all;
      for (const auto& r : v.reasons) all += r + "\n";
      EXPECT_EQ((mask & 4) != 0, all.find("2 process restart") != std::string::npos) << all;
      EXPECT_EQ((mask & 8) != 0, all.find("safe state 1 time") != std::string::npos) << all;
      EXPECT_EQ((mask & 16) != 0, all.find("7 input sample") != std::string::npos) << all;
      EXPECT_EQ((mask & 32) != 0, all.find("12 frame") != std::string::npos) << all;
      EXPECT_EQ((mask & 64) != 0, all.find("observer process 'recorder'") != std::string::npos) << all;
      EXPECT_EQ((mask & 128) != 0, all.find("CPU watchdog demoted") != std::string::npos) << all;
    } else {
      EXPECT_EQ(v.result, RunResult::ok) << mask;
      EXPECT_EQ(v.exit_code, 0) << mask;
      EXPECT_TRUE(v.reasons.empty()) << mask;
    }
    ++checked;
  }
  EXPECT_EQ(checked, 256);
  EXPECT_EQ(to_string(RunResult::degraded), "degraded");
}

}  // namespace
}  // namespace hil::launch
