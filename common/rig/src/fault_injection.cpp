#include "hil/rig/fault_injection.h"

#include <time.h>

#include <cerrno>
#include <cmath>

#include "hil/app/app.h"

namespace hil::rig {

void InjectedDelay::add_options(CLI::App& app) {
  app.add_option("--inject-delay-ms", delay_ms, "test: sleep this long in each step before publishing [ms]")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--inject-delay-after-steps", after_steps, "test: start the injected delay at this step");
  app.add_option("--inject-delay-steps", for_steps, "test: inject the delay for this many steps (0: until the end)");
  app.add_option("--inject-spin-after-steps", spin_after_steps, "test: busy-loop at this step (with --inject-spin-s)");
  app.add_option("--inject-spin-s", spin_s, "test: busy-loop this long [s, wall time; ends early on SIGINT/SIGTERM]")
      ->check(CLI::Range(0.0, 600.0));
}

void InjectedDelay::apply(std::uint64_t step) const noexcept {
  if (spin_s > 0.0 && step == spin_after_steps) {
    timespec start{};
    clock_gettime(CLOCK_MONOTONIC, &start);
    const double end_s = static_cast<double>(start.tv_sec) + static_cast<double>(start.tv_nsec) * 1e-9 + spin_s;
    for (timespec now = start; !hil::app::stop_requested();) {  // no sleep, no syscall but the clock (vDSO)
      clock_gettime(CLOCK_MONOTONIC, &now);
      if (static_cast<double>(now.tv_sec) + static_cast<double>(now.tv_nsec) * 1e-9 >= end_s) break;
    }
  }
  if (!active(step)) return;
  const auto ns = static_cast<long long>(std::llround(delay_ms * 1e6));
  timespec ts{static_cast<time_t>(ns / 1'000'000'000), static_cast<long>(ns % 1'000'000'000)};
  while (clock_nanosleep(CLOCK_MONOTONIC, 0, &ts, &ts) == EINTR) {
  }
}

}  // namespace hil::rig
