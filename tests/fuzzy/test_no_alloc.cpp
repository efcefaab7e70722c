// The cyclic calls allocate nothing.
//
// Two independent guards:
// 1. Eigen's own: this target and hil_fuzzy are compiled with
//    EIGEN_RUNTIME_NO_MALLOC and the calls run inside
//    set_is_malloc_allowed(false). Eigen reports a violation through
//    eigen_assert, which is compiled out when NDEBUG is defined (Release,
//    RelWithDebInfo), so this guard bites in Debug builds only.
// 2. A counter on the C allocator itself, valid in every build type: glibc
//    lets a program replace malloc & co. (the libc versions stay reachable as
//    __libc_*), which catches Eigen (it calls malloc), operator new (libstdc++
//    calls malloc) and C code alike.
#include <gtest/gtest.h>

#include <Eigen/Core>

#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <vector>

#include "hil/fuzzy/tuner.h"
#include "hil/fuzzy/type_reduction.h"
#include "test_util.h"

#ifndef EIGEN_RUNTIME_NO_MALLOC
#error "test_fuzzy must be compiled with EIGEN_RUNTIME_NO_MALLOC"
#endif

// Not under AddressSanitizer: it owns malloc itself (replacing it crashes at start-up).
#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__)
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);
}
namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
inline void note() {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace
extern "C" {
void* malloc(std::size_t n) noexcept {
  note();
  return __libc_malloc(n);
}
void* calloc(std::size_t a, std::size_t b) noexcept {
  note();
  return __libc_calloc(a, b);
}
void* realloc(void* p, std::size_t n) noexcept {
  note();
  return __libc_realloc(p, n);
}
void* aligned_alloc(std::size_t al, std::size_t n) noexcept {
  note();
  return __libc_memalign(al, n);
}
int posix_memalign(void** out, std::size_t al, std::size_t n) noexcept {
  note();
  *out = __libc_memalign(al, n);
  return *out ? 0 : 12;  // ENOMEM
}
void* memalign(std::size_t al, std::size_t n) noexcept {
  note();
  return __libc_memalign(al, n);
}
void free(void* p) noexcept { __libc_free(p); }
}
#define HIL_COUNTS_ALLOCATIONS 1
#endif

namespace hil::fuzzy {
namespace {

// Without the counter every count below would be 0: skip rather than pass.
class NoAlloc : public ::testing::Test {
 protected:
  void SetUp() override {
#ifndef HIL_COUNTS_ALLOCATIONS
    GTEST_SKIP() << "the malloc counter needs glibc and no AddressSanitizer (which replaces malloc itself)";
#endif
  }
};

// Runs `f` with both guards armed; returns the number of heap allocations.
template <class F>
long allocations_in(F&& f) {
#ifdef HIL_COUNTS_ALLOCATIONS
  g_allocations = 0;
  g_counting = true;
#endif
  Eigen::internal::set_is_malloc_allowed(false);
  f();
  Eigen::internal::set_is_malloc_allowed(true);
#ifdef HIL_COUNTS_ALLOCATIONS
  g_counting = false;
  return g_allocations.load();
#else
  return 0;
#endif
}

TEST_F(NoAlloc, CounterWorks) {
#ifdef HIL_COUNTS_ALLOCATIONS
  // The proof below is only worth something if the counter sees allocations.
  const long n = allocations_in([] {
    Eigen::internal::set_is_malloc_allowed(true);  // this one is supposed to allocate
    std::vector<double> v(100, 1.0);
    Eigen::VectorXd e(100);
    e.setOnes();
    EXPECT_EQ(v[3] + e(3), 2.0);
  });
  EXPECT_GE(n, 2);
#endif
}

TEST_F(NoAlloc, EvaluateGradientAndTunerUpdate) {
  for (std::size_t m : {9u, 25u, 49u}) {
    for (Reducer r : {Reducer::km, Reducer::ekm, Reducer::eiasc}) {
      for (FuzzyType type : {FuzzyType::type2, FuzzyType::type1}) {
        Network net = test::random_network(type, 3, m, 5, m, r, {0, 1, 2, 3, 4});
        std::mt19937_64 rng(1);
        const Eigen::VectorXd x = test::random_input(net.n_inputs(), rng);
        const Eigen::VectorXd dJ = Eigen::VectorXd::Ones(5);
        Eigen::VectorXd grad = Eigen::VectorXd::Zero(net.n_parameters());
        Eigen::VectorXd step = Eigen::VectorXd::Constant(net.n_parameters(), 1e-3);
        OnlineTrainer trainer(net);
        OnlineOptions on;
        on.enabled = true;
        bool ok = true;
        const long n = allocations_in([&] {
          for (int t = 0; t < 10; ++t) {
            net.evaluate(x);
            ok = net.accumulate_gradient(dJ, grad) && ok;
            net.apply_step(step);
            net.evaluate(x.data());
            ok = trainer.step(net, dJ.data(), on).applied && ok;
          }
        });
        EXPECT_EQ(n, 0) << "rules " << m << " reducer " << to_string(r);
        EXPECT_TRUE(ok);  // every call above did its work
      }
    }
  }
}

TEST_F(NoAlloc, GainTunerCycle) {
  for (std::size_t m : {9u, 25u, 49u}) {
    TunerConfig cfg;
    cfg.shape.n_rules = m;
    cfg.online.enabled = true;
    GainTuner tuner(cfg);
    const double x[3] = {0.1, -0.4, 0.7};
    const double dJ[5] = {0.1, -0.2, 0.3, 0.0, 0.05};
    int applied = 0;
    const long n = allocations_in([&] {
      for (int t = 0; t < 20; ++t) {
        const hil::Gains g = tuner.update(x);
        EXPECT_TRUE(gains_admissible(g));
        applied += (t % 2 ? tuner.learn(dJ) : tuner.learn_from_gain_error(dJ)).applied ? 1 : 0;
      }
      tuner.reset();
    });
    EXPECT_EQ(n, 0) << "rules " << m;
    EXPECT_EQ(applied, 20);
  }
}

TEST_F(NoAlloc, Reducers) {
  const std::vector<double> y{-1, 0, 0.5, 2, 3}, wl{0.1, 0.2, 0.1, 0.3, 0.2}, wu{0.5, 0.4, 0.9, 0.6, 0.3};
  double sink = 0.0;
  const long n = allocations_in([&] {
    for (Reducer r : {Reducer::km, Reducer::ekm, Reducer::eiasc})
      sink += reduce_left(r, y, wl, wu).value + reduce_right(r, y, wl, wu).value;
  });
  EXPECT_EQ(n, 0);
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace
}  // namespace hil::fuzzy
