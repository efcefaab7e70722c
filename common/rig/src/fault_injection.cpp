#include "hil/rig/fault_injection.h"

#include <time.h>

#include <cerrno>
#include <cmath>

namespace hil::rig {

void InjectedDelay::add_options(CLI::App& app) {
  app.add_option("--inject-delay-ms", delay_ms, "test: sleep this long in each step before publishing [ms]")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--inject-delay-after-steps", after_steps, "test: start the injected delay at this step");
  app.add_option("--inject-delay-steps", for_steps, "test: inject the delay for this many steps (0: until the end)");
}

void InjectedDelay::apply(std::uint64_t step) const noexcept {
  if (!active(step)) return;
  const auto ns = static_cast<long long>(std::llround(delay_ms * 1e6));
  timespec ts{static_cast<time_t>(ns / 1'000'000'000), static_cast<long>(ns % 1'000'000'000)};
  while (clock_nanosleep(CLOCK_MONOTONIC, 0, &ts, &ts) == EINTR) {
  }
}

}  // namespace hil::rig
