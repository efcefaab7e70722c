// The CPU watchdog (cpu_watchdog.h): its rule against samples written out by
// hand and enumerated, /proc read back against what this process did, and
// the real thing: a SCHED_FIFO thread that spins is demoted within two
// windows while a real-time thread that sleeps between cycles is left alone.
// The last part needs CAP_SYS_NICE (root in CI) and skips with a message
// where SCHED_FIFO is refused.

#include <gtest/gtest.h>

#include <pthread.h>
#include <sched.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <time.h>

#include <atomic>
#include <iostream>
#include <chrono>
#include <thread>

#include "hil/rig/cpu_watchdog.h"

namespace hil::rig {
namespace {

using namespace std::chrono_literals;

ThreadCpu thread_at(pid_t tid, std::uint64_t run_ns, int policy) {
  ThreadCpu t;
  t.tid = tid;
  t.run_ns = run_ns;
  t.policy = policy;
  t.priority = policy == SCHED_OTHER ? 0 : 50;
  t.name = "t" + std::to_string(tid);
  return t;
}

TEST(CpuWatchdog, RuleByHand) {
  const std::uint64_t window = 1'000'000'000;
  const std::vector<ThreadCpu> before{thread_at(1, 0, SCHED_FIFO), thread_at(2, 0, SCHED_FIFO),
                                      thread_at(3, 0, SCHED_OTHER), thread_at(4, 0, SCHED_RR),
                                      thread_at(5, 900'000'000, SCHED_FIFO)};
  const std::vector<ThreadCpu> after{
      thread_at(1, 950'000'000, SCHED_FIFO),    // spins: over 0.8
      thread_at(2, 300'000'000, SCHED_FIFO),    // works: under
      thread_at(3, 1'000'000'000, SCHED_OTHER), // spins but is fair-scheduled: not ours to demote
      thread_at(4, 810'000'000, SCHED_RR),      // SCHED_RR counts as real time
      thread_at(5, 100'000'000, SCHED_FIFO),    // time went backwards: a reused tid, skipped
      thread_at(6, 990'000'000, SCHED_FIFO)};   // new in this window: no baseline yet
  const auto o = overruns(before, after, window, 0.8);
  ASSERT_EQ(o.size(), 2U);
  EXPECT_EQ(o[0].thread.tid, 1);
  EXPECT_DOUBLE_EQ(o[0].share, 0.95);
  EXPECT_EQ(o[1].thread.tid, 4);
  EXPECT_TRUE(overruns(before, after, window, 0.8, 1).size() == 1U);  // the watchdog's own thread is skipped
  EXPECT_TRUE(overruns(before, after, 0, 0.8).empty());               // no time passed: nothing to say
}

TEST(CpuWatchdog, RuleEnumerated) {
  // share = ran / window on a grid: reported exactly when real-time and share > budget.
  for (const int policy : {SCHED_OTHER, SCHED_FIFO, SCHED_RR, SCHED_BATCH}) {
    for (int ran_pct = 0; ran_pct <= 100; ran_pct += 5) {
      for (int budget_pct = 0; budget_pct <= 100; budget_pct += 10) {
        const std::uint64_t window = 200'000'000;
        const std::vector<ThreadCpu> before{thread_at(7, 1000, policy)};
        const std::vector<ThreadCpu> after{thread_at(7, 1000 + window / 100 * ran_pct, policy)};
        const bool rt = policy == SCHED_FIFO || policy == SCHED_RR;
        const bool want = rt && ran_pct > budget_pct;
        EXPECT_EQ(overruns(before, after, window, budget_pct / 100.0).size(), want ? 1U : 0U)
            << "policy " << policy << " ran " << ran_pct << " % budget " << budget_pct << " %";
      }
    }
  }
}

TEST(CpuWatchdog, ReadsThisProcessesThreads) {
  // The busy thread measures its own CPU time (CLOCK_THREAD_CPUTIME_ID), the
  // second method: it spins until it has run 50 ms between two reads.
  std::atomic<int> phase{0};
  std::atomic<pid_t> tid{0};
  std::atomic<std::int64_t> own_ns{0};
  std::vector<ThreadCpu> a;
  std::vector<ThreadCpu> b;
  auto cpu_ns = [] {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
  };
  std::thread busy([&] {
    pthread_setname_np(pthread_self(), "hil-test-busy");
    tid = static_cast<pid_t>(::syscall(SYS_gettid));
    while (phase == 0) std::this_thread::yield();
    const std::int64_t t0 = cpu_ns();
    while (cpu_ns() - t0 < 50'000'000) {
    }
    own_ns = cpu_ns() - t0;
    phase = 2;
    while (phase != 3) std::this_thread::yield();
  });
  while (tid == 0) std::this_thread::yield();
  a = read_threads();
  phase = 1;
  while (phase != 2) std::this_thread::sleep_for(1ms);
  b = read_threads();
  phase = 3;
  busy.join();
  auto find = [&](const std::vector<ThreadCpu>& v) {
    for (const auto& t : v) {
      if (t.tid == tid) return t;
    }
    return ThreadCpu{};
  };
  const ThreadCpu ta = find(a);
  const ThreadCpu tb = find(b);
  ASSERT_EQ(tb.tid, tid.load());
  EXPECT_EQ(tb.name, "hil-test-busy");
  EXPECT_EQ(tb.policy, SCHED_OTHER);
  // schedstat saw at least the CPU time the thread counted itself (and not
  // much more: the yields around it are short).
  EXPECT_GE(tb.run_ns - ta.run_ns, static_cast<std::uint64_t>(own_ns.load())) << own_ns.load();
  EXPECT_LT(tb.run_ns - ta.run_ns, static_cast<std::uint64_t>(own_ns.load()) + 200'000'000U);
  EXPECT_GE(a.size(), 2U);  // this thread and the busy one at least
}

TEST(CpuWatchdog, DemotesASpinningFifoThreadAndSparesOneThatSleeps) {
  sched_param probe{};
  probe.sched_priority = 1;
  std::atomic<int> refused{0};
  std::thread check([&] { refused = pthread_setschedparam(pthread_self(), SCHED_FIFO, &probe); });
  check.join();
  if (refused != 0) GTEST_SKIP() << "SCHED_FIFO refused here (needs CAP_SYS_NICE / an rtprio limit): not run";

  CpuWatchdog watchdog({0.5, 0.2, 99});
  std::atomic<bool> stop{false};
  std::atomic<pid_t> spinner{0};
  std::atomic<pid_t> sleeper{0};
  std::thread spin([&] {
    sched_param sp{};
    sp.sched_priority = 1;
    pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
    spinner = static_cast<pid_t>(::syscall(SYS_gettid));
    const auto end = std::chrono::steady_clock::now() + 10s;  // bounded if the watchdog failed
    while (!stop && std::chrono::steady_clock::now() < end) {
    }
  });
  std::thread cyclic([&] {
    sched_param sp{};
    sp.sched_priority = 2;
    pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
    sleeper = static_cast<pid_t>(::syscall(SYS_gettid));
    while (!stop) std::this_thread::sleep_for(1ms);  // a cyclic thread: sleeps to its next period
  });
  while (spinner == 0 || sleeper == 0) std::this_thread::sleep_for(1ms);
  const auto start = std::chrono::steady_clock::now();
  while (watchdog.demotions() == 0 && std::chrono::steady_clock::now() - start < 5s) std::this_thread::sleep_for(10ms);
  const int spinner_policy = sched_getscheduler(spinner);
  const int sleeper_policy = sched_getscheduler(sleeper);
  const auto took = std::chrono::steady_clock::now() - start;
  stop = true;
  spin.join();
  cyclic.join();
  EXPECT_TRUE(watchdog.realtime()) << "the watchdog itself must run at SCHED_FIFO to preempt a spin";
  ASSERT_EQ(watchdog.demotions(), 1U) << watchdog.last_demotion();
  EXPECT_EQ(spinner_policy, SCHED_OTHER);
  EXPECT_EQ(sleeper_policy, SCHED_FIFO);
  EXPECT_NE(watchdog.last_demotion().find("thread " + std::to_string(spinner.load())), std::string::npos)
      << watchdog.last_demotion();
  EXPECT_GT(watchdog.max_share(), 0.5);
  std::cout << "demoted after " << std::chrono::duration<double>(took).count() << " s (windows of 0.2 s)\n";
}

}  // namespace
}  // namespace hil::rig
