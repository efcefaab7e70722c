// The cyclic calls allocate nothing: the global operator new of this test
// binary is replaced by a counting one, and the count is compared around
// update() / offer() / check_gains() after the objects have been constructed
// (construction may allocate: it is configuration time).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "hil/control/force_loop.h"
#include "hil/control/gains.h"
#include "hil/control/valve_loop.h"

namespace {
std::atomic<long> g_allocations{0};

void* counted_alloc(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* counted_aligned_alloc(std::size_t n, std::align_val_t al) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  const std::size_t a = static_cast<std::size_t>(al);
  const std::size_t size = (n + a - 1) / a * a;
  if (void* p = std::aligned_alloc(a, size == 0 ? a : size)) return p;
  throw std::bad_alloc();
}
}  // namespace

void* operator new(std::size_t n) { return counted_alloc(n); }
void* operator new[](std::size_t n) { return counted_alloc(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  try {
    return counted_alloc(n);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  try {
    return counted_alloc(n);
  } catch (...) {
    return nullptr;
  }
}
void* operator new(std::size_t n, std::align_val_t a) { return counted_aligned_alloc(n, a); }
void* operator new[](std::size_t n, std::align_val_t a) { return counted_aligned_alloc(n, a); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

namespace hil::control {
namespace {

long allocations() { return g_allocations.load(std::memory_order_relaxed); }

TEST(NoAllocation, TheCounterSeesAllocations) {
  const long before = allocations();
  int* p = new int(3);
  const long after = allocations();
  delete p;
  EXPECT_EQ(after - before, 1);
}

TEST(NoAllocation, CyclicCallsAllocateNothing) {
  ForceLoopParams fp;
  ForceLoop force(fp);
  ForceLoopParams fm = fp;
  fm.wheel_accel_source = WheelAccelSource::model;
  ForceLoop force_model(fm);
  ValveLoopParams vp;
  ValveLoop dynamic(vp);
  OrdinarySmcValve ordinary(vp);
  GainGuard guard(recommended_fixed_gains());
  Gains bad = recommended_fixed_gains();
  bad.lambda2 = -1.0;
  force.reset(0.0);
  dynamic.reset(0.0);
  ordinary.reset(0.0);

  PlantState st;
  const long before = allocations();
  double sink = 0.0;
  for (int k = 0; k < 2000; ++k) {
    st.stamp.frame_seq = static_cast<std::uint64_t>(k);
    st.z_s_m = 0.01 * std::sin(0.01 * k);
    st.dz_s_mps = 0.1 * std::cos(0.01 * k);
    st.ddz_s_mps2 = std::sin(0.02 * k);
    st.dz_u_mps = 0.2 * std::sin(0.05 * k);
    st.ddz_u_mps2 = 5.0 * std::cos(0.05 * k);
    st.f_a_n = 500.0 * std::sin(0.01 * k);
    st.x_sp_m = 1e-4 * std::sin(0.03 * k);
    st.valid = (k % 97) != 0;  // the hold path too
    const bool accepted = guard.offer((k % 50) == 0 ? bad : recommended_fixed_gains());
    const ForceDemand d = force.update(st, guard.gains());
    const ForceDemand dm = force_model.update(st, guard.gains());
    const ValveCommand c1 = dynamic.update(st, d, guard.gains());
    const ValveCommand c2 = ordinary.update(st, dm, guard.gains());
    const GainCheck chk = check_gains(bad);
    sink += d.f_d_n + c1.i_sv_m + c2.i_sv_m + (accepted ? 1.0 : 0.0) + (chk.ok() ? 1.0 : 0.0);
  }
  const long after = allocations();
  EXPECT_EQ(after - before, 0);
  EXPECT_TRUE(std::isfinite(sink));
  EXPECT_GT(guard.rejected_count(), 0u);
}

}  // namespace
}  // namespace hil::control
