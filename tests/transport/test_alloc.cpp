// The cyclic path allocates nothing on the caller's thread after warm-up:
// conversions, write(), wait_take(), take(), counters() - with a BEST_EFFORT
// topic. A RELIABLE writer allocates inside Fast DDS 2.9.1 itself
// (StatefulWriter::unsent_change_added_to_history -> for_matched_readers,
// ~10 per write, found with gdb): measured and reported, not asserted.

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <iostream>
#include <new>

#include "hil/transport/convert.h"
#include "test_util.h"

namespace {
std::atomic<bool> g_counting{false};
std::atomic<std::uint64_t> g_all_threads{0};
thread_local bool t_counting = false;
thread_local std::uint64_t t_this_thread = 0;

void note_alloc() noexcept {
  if (t_counting) ++t_this_thread;
  if (g_counting.load(std::memory_order_relaxed)) g_all_threads.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

// Replacement allocation functions for the whole test binary; they also see
// Fast DDS's allocations (it is linked dynamically).
void* operator new(std::size_t n) {
  note_alloc();
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  note_alloc();
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  note_alloc();
  return std::malloc(n == 0 ? 1 : n);
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  note_alloc();
  return std::malloc(n == 0 ? 1 : n);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace hil::transport::test {
namespace {

struct Counts {
  std::uint64_t caller = 0;
  std::uint64_t all = 0;
};

/// `cycles` plant-state cycles (convert, write, wait_take, convert back,
/// counters) after 200 of warm-up.
Counts measure(Participant& a, Participant& b, const std::string& topic, const QosConfig& q, std::uint64_t cycles) {
  Writer<hil_idl::PlantState> w(a, topic, q);
  Reader<hil_idl::PlantState> r(b, topic, q);
  EXPECT_TRUE(w.wait_for_matched(1, kMatchTimeout));
  EXPECT_TRUE(r.wait_for_matched(1, kMatchTimeout));
  hil::PlantState in;
  hil_idl::PlantState idl;
  hil_idl::PlantState got;
  hil::PlantState out;
  SampleMeta meta;
  auto cycle = [&](std::uint64_t k) {
    in.stamp.frame_seq = k;
    in.z_s_m = static_cast<double>(k) * 1e-3;
    to_idl(in, idl);
    bool ok = w.write(idl, static_cast<std::int64_t>(k) * 1000);
    ok = r.wait_take(got, meta, std::chrono::seconds(2)) && ok;
    from_idl(got, out);
    (void)w.counters();
    (void)r.counters();
    (void)r.take(got, meta);  // nothing left: the empty take path
    return ok && out.stamp.frame_seq == k;
  };
  for (std::uint64_t k = 1; k <= 200; ++k) EXPECT_TRUE(cycle(k));
  t_this_thread = 0;
  g_all_threads = 0;
  t_counting = true;
  g_counting = true;
  bool all_ok = true;
  for (std::uint64_t k = 201; k < 201 + cycles; ++k) all_ok = cycle(k) && all_ok;
  g_counting = false;
  t_counting = false;
  EXPECT_TRUE(all_ok);
  return {t_this_thread, g_all_threads.load()};
}

class Alloc : public DdsTest {};

TEST_F(Alloc, CyclicPathAllocatesNothingOnCallerThread) {
  constexpr std::uint64_t kCycles = 2000;
  Participant a(loopback(119, "alloc_a"));
  Participant b(loopback(119, "alloc_b"));
  note_shm();

  QosConfig best_effort;
  best_effort.reliability = Reliability::best_effort;
  best_effort.deadline_s = 1.0;
  const Counts be = measure(a, b, "hil/plant_state_be", best_effort, kCycles);

  QosConfig best_effort_no_ds = best_effort;
  best_effort_no_ds.data_sharing = DataSharing::off;
  const Counts be_shm = measure(a, b, "hil/plant_state_be_shm", best_effort_no_ds, kCycles);

  QosConfig reliable;
  reliable.deadline_s = 1.0;
  const Counts rel = measure(a, b, "hil/plant_state_rel", reliable, kCycles);
  note_shm();

  auto per = [&](std::uint64_t n) { return static_cast<double>(n) / static_cast<double>(kCycles); };
  std::cout << "[measured] heap allocations per cycle (write + wait_take + take + conversions + counters), "
               "caller thread / all threads:\n"
            << "[measured]   best_effort, data sharing : " << per(be.caller) << " / " << per(be.all) << "\n"
            << "[measured]   best_effort, SHM transport: " << per(be_shm.caller) << " / " << per(be_shm.all) << "\n"
            << "[measured]   reliable, data sharing    : " << per(rel.caller) << " / " << per(rel.all) << "\n";
  EXPECT_EQ(be.caller, 0U) << "the best-effort cyclic path must not allocate";
}

TEST_F(Alloc, WaiterAllocatesNothingOnCallerThread) {
  Participant a(loopback(120, "walloc_a"));
  Participant b(loopback(120, "walloc_b"));
  QosConfig q;
  q.reliability = Reliability::best_effort;
  Writer<hil_idl::PlantState> ws(a, "hil/plant_state", q);
  Writer<hil_idl::ForceDemand> wd(a, "hil/force_demand", q);
  Reader<hil_idl::PlantState> rs(b, "hil/plant_state", q);
  Reader<hil_idl::ForceDemand> rd(b, "hil/force_demand", q);
  ASSERT_TRUE(ws.wait_for_matched(1, kMatchTimeout));
  ASSERT_TRUE(wd.wait_for_matched(1, kMatchTimeout));
  ASSERT_TRUE(rs.wait_for_matched(1, kMatchTimeout));
  ASSERT_TRUE(rd.wait_for_matched(1, kMatchTimeout));
  note_shm();
  Waiter waiter;
  waiter.add(rs);
  waiter.add(rd);
  hil_idl::PlantState s;
  hil_idl::ForceDemand d;
  auto cycle = [&](std::uint64_t k) {
    s.stamp().frame_seq(k);
    d.stamp().frame_seq(k);
    bool ok = ws.write(s);
    ok = waiter.wait(std::chrono::seconds(2)) && ok;  // any: the state
    ok = wd.write(d) && ok;
    ok = waiter.wait_all(std::chrono::seconds(2)) && ok;
    ok = rs.take(s) && rd.take(d) && ok;
    return ok && s.stamp().frame_seq() == k && d.stamp().frame_seq() == k;
  };
  for (std::uint64_t k = 1; k <= 200; ++k) ASSERT_TRUE(cycle(k));
  t_this_thread = 0;
  t_counting = true;
  bool all_ok = true;
  for (std::uint64_t k = 201; k <= 1200; ++k) all_ok = cycle(k) && all_ok;
  t_counting = false;
  EXPECT_TRUE(all_ok);
  std::cout << "[measured] Waiter wait + wait_all cycle (best effort): " << t_this_thread
            << " allocations on the caller's thread in 1000 cycles\n";
  EXPECT_EQ(t_this_thread, 0U);
}

}  // namespace
}  // namespace hil::transport::test
