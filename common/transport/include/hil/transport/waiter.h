#pragma once
/// @file waiter.h
/// Waits on several readers at once (e.g. the valve controller in lockstep:
/// plant state AND force demand of step k). One WaitSet with each reader's
/// "untaken sample" ReadCondition and a guard for interrupt().
///
///     Waiter w;  w.add(state_reader);  w.add(demand_reader);
///     while (!w.wait(timeout)) { ... }   // then take from each
///
/// wait() and wait_all() are allocation-free once every reader is added.
/// Destroy a Waiter before the readers added to it (it keeps their
/// conditions). Only one thread may wait on a Waiter at a time.

#include <chrono>
#include <memory>

#include "hil/transport/endpoint.h"

namespace hil::transport {

class Waiter {
 public:
  Waiter();
  ~Waiter();
  Waiter(const Waiter&) = delete;
  Waiter& operator=(const Waiter&) = delete;

  /// @throws std::runtime_error if DDS refuses to attach the condition
  void add(const detail::ReaderCore& reader);
  template <class R>
  void add(const R& reader) {
    add(reader.core());
  }

  /// Blocks until any added reader has an untaken sample (true), `timeout`
  /// passes or interrupt() is called (false).
  bool wait(std::chrono::nanoseconds timeout) noexcept;
  /// Blocks until EVERY added reader has an untaken sample (true) or
  /// `timeout` passes / interrupt() (false).
  bool wait_all(std::chrono::nanoseconds timeout) noexcept;
  void interrupt() noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hil::transport
