#pragma once
/// @file fault_injection.h
/// Faults a test can inject into a service from its command line:
///
///   --inject-delay-ms X            sleep X ms in the cyclic step, before publishing
///   --inject-delay-after-steps N   ... from the N-th step on (default 0)
///   --inject-delay-steps M         ... for M steps (default 0: until the end)
///   --inject-spin-after-steps N    busy-loop (never yielding the CPU) at the N-th step
///   --inject-spin-s S              ... for S seconds of wall time (or until SIGINT/SIGTERM)
///
/// The spin is what a middleware or driver thread caught in a loop does to
/// a real-time process (issue 20, case 11): at SCHED_FIFO nothing of lower
/// priority runs on that CPU until it ends or the CPU watchdog demotes it.
///
/// The sleep happens exactly where a slow computation would: after the
/// output is computed, before it is written.

#include <CLI/CLI.hpp>

#include <cstdint>

namespace hil::rig {

struct InjectedDelay {
  double delay_ms = 0.0;
  std::uint64_t after_steps = 0;
  std::uint64_t for_steps = 0;
  std::uint64_t spin_after_steps = 0;
  double spin_s = 0.0;

  void add_options(CLI::App& app);
  bool active(std::uint64_t step) const noexcept {
    return delay_ms > 0.0 && step >= after_steps && (for_steps == 0 || step < after_steps + for_steps);
  }
  /// Sleeps delay_ms if active at `step` (the service's step counter), and
  /// spins spin_s at step spin_after_steps.
  void apply(std::uint64_t step) const noexcept;
};

}  // namespace hil::rig
