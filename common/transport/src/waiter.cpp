#include "hil/transport/waiter.h"

#include <stdexcept>
#include <vector>

#include <fastdds/dds/core/condition/GuardCondition.hpp>
#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <fastdds/dds/subscriber/ReadCondition.hpp>

namespace hil::transport {

namespace dds = eprosima::fastdds::dds;

struct Waiter::Impl {
  dds::WaitSet waitset;   // every reader: wakes on any
  dds::WaitSet pending;   // wait_all(): only the readers still without data
  dds::GuardCondition guard;
  dds::ConditionSeq active;
  std::vector<dds::ReadCondition*> conditions;
  std::vector<char> in_pending;
};

Waiter::Waiter() : impl_(std::make_unique<Impl>()) {
  if (impl_->waitset.attach_condition(impl_->guard) != ReturnCode_t::RETCODE_OK ||
      impl_->pending.attach_condition(impl_->guard) != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("hil::transport: Waiter: cannot attach its guard condition");
  }
}

Waiter::~Waiter() {
  for (std::size_t i = 0; i < impl_->conditions.size(); ++i) {
    impl_->waitset.detach_condition(*impl_->conditions[i]);
    if (impl_->in_pending[i] != 0) impl_->pending.detach_condition(*impl_->conditions[i]);
  }
  impl_->waitset.detach_condition(impl_->guard);
  impl_->pending.detach_condition(impl_->guard);
}

void Waiter::add(const detail::ReaderCore& reader) {
  dds::ReadCondition* c = reader.read_condition();
  if (c == nullptr || impl_->waitset.attach_condition(*c) != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("hil::transport: Waiter: cannot attach the reader of '" + reader.topic_name() + "'");
  }
  if (impl_->pending.attach_condition(*c) != ReturnCode_t::RETCODE_OK) {
    impl_->waitset.detach_condition(*c);
    throw std::runtime_error("hil::transport: Waiter: cannot attach the reader of '" + reader.topic_name() + "'");
  }
  impl_->conditions.push_back(c);
  impl_->in_pending.push_back(1);
  impl_->active.reserve(impl_->conditions.size() + 1);
}

namespace {
eprosima::fastrtps::Duration_t to_dds(std::chrono::nanoseconds d) noexcept {
  if (d.count() <= 0) return eprosima::fastrtps::Duration_t(0, 0);
  return eprosima::fastrtps::Duration_t(static_cast<std::int32_t>(d.count() / 1'000'000'000),
                                        static_cast<std::uint32_t>(d.count() % 1'000'000'000));
}
}  // namespace

bool Waiter::wait(std::chrono::nanoseconds timeout) noexcept {
  for (auto* c : impl_->conditions) {
    if (c->get_trigger_value()) return true;
  }
  impl_->active.clear();
  const ReturnCode_t rc = impl_->waitset.wait(impl_->active, to_dds(timeout));
  if (impl_->guard.get_trigger_value()) {
    impl_->guard.set_trigger_value(false);
    return false;
  }
  if (rc != ReturnCode_t::RETCODE_OK) return false;
  for (auto* c : impl_->conditions) {
    if (c->get_trigger_value()) return true;
  }
  return false;
}

bool Waiter::wait_all(std::chrono::nanoseconds timeout) noexcept {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (true) {
    bool all = true;
    for (auto* c : impl_->conditions) all = all && c->get_trigger_value();
    if (all) return true;
    const auto left = std::chrono::duration_cast<std::chrono::nanoseconds>(deadline - std::chrono::steady_clock::now());
    if (left <= std::chrono::nanoseconds::zero()) return false;
    // Wait only on the readers still without data (a ready one would wake
    // the WaitSet at once). Re-attaching reuses the WaitSet's storage.
    for (std::size_t i = 0; i < impl_->conditions.size(); ++i) {
      const bool ready = impl_->conditions[i]->get_trigger_value();
      if (ready && impl_->in_pending[i] != 0) {
        impl_->pending.detach_condition(*impl_->conditions[i]);
        impl_->in_pending[i] = 0;
      } else if (!ready && impl_->in_pending[i] == 0) {
        impl_->pending.attach_condition(*impl_->conditions[i]);
        impl_->in_pending[i] = 1;
      }
    }
    impl_->active.clear();
    const ReturnCode_t rc = impl_->pending.wait(impl_->active, to_dds(left));
    if (impl_->guard.get_trigger_value()) {
      impl_->guard.set_trigger_value(false);
      return false;
    }
    if (rc == ReturnCode_t::RETCODE_TIMEOUT) {
      bool all_now = true;
      for (auto* c : impl_->conditions) all_now = all_now && c->get_trigger_value();
      return all_now;
    }
  }
}

void Waiter::interrupt() noexcept { impl_->guard.set_trigger_value(true); }

}  // namespace hil::transport
