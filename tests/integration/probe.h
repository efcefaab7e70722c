#pragma once
// A passive supervision observer for the rig tests: RigStatus transitions and
// the latest Health of every process, gathered by callback readers.

#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <algorithm>
#include <string>
#include <thread>
#include <vector>

#include "hil/rig/rig_config.h"
#include "hil/rig/topics.h"
#include "hil/transport/transport.h"

namespace hil::rig::test {

struct StatusEvent {
  std::string process;
  hil_idl::ProcessState state;
  std::uint64_t frame_seq;
  std::uint64_t deadline_missed;
  std::string detail;
};

class SupervisionProbe {
 public:
  SupervisionProbe(const RigConfig& rig, const std::string& name)
      : participant_(rig.participant(name)),
        status_r_(participant_, std::string(topic_name(Topic::rig_status)),
                  observer_qos(rig.qos_of(Topic::rig_status), 1024),
                  [this](const hil_idl::RigStatus& s, const transport::SampleMeta&) { on_status(s); }),
        health_r_(participant_, std::string(topic_name(Topic::health)), observer_qos(rig.qos_of(Topic::health), 1024),
                  [this](const hil_idl::Health& h, const transport::SampleMeta&) { on_health(h); }) {}

  /// Every state change of `process` in order (periodic repeats collapsed).
  std::vector<StatusEvent> transitions(const std::string& process) const {
    std::lock_guard<std::mutex> lock(m_);
    std::vector<StatusEvent> out;
    for (const auto& e : events_) {
      if (e.process != process) continue;
      if (out.empty() || out.back().state != e.state) out.push_back(e);
    }
    return out;
  }
  bool seen_state(const std::string& process, hil_idl::ProcessState s) const {
    for (const auto& e : transitions(process)) {
      if (e.state == s) return true;
    }
    return false;
  }
  /// True once `process` reported `s` after it had reported `after`.
  bool seen_state_after(const std::string& process, hil_idl::ProcessState after,
                        const std::function<bool(hil_idl::ProcessState)>& pred) const {
    bool armed = false;
    for (const auto& e : transitions(process)) {
      if (e.state == after) armed = true;
      else if (armed && pred(e.state)) return true;
    }
    return false;
  }
  std::optional<StatusEvent> last_status(const std::string& process) const {
    std::lock_guard<std::mutex> lock(m_);
    for (auto it = events_.rbegin(); it != events_.rend(); ++it) {
      if (it->process == process) return *it;
    }
    return std::nullopt;
  }
  std::optional<hil_idl::Health> health(const std::string& process) const {
    std::lock_guard<std::mutex> lock(m_);
    const auto it = health_.find(process);
    if (it == health_.end()) return std::nullopt;
    return it->second;
  }
  /// Largest deadline-missed count `process` reported for `topic` (offered or requested).
  std::uint64_t deadline_missed(const std::string& process, const std::string& topic, bool offered) const {
    std::lock_guard<std::mutex> lock(m_);
    const auto it = max_deadline_.find(process + (offered ? "|w|" : "|r|") + topic);
    return it == max_deadline_.end() ? 0 : it->second;
  }
  /// Polls `pred` every 10 ms up to `timeout`.
  static bool eventually(const std::function<bool()>& pred, std::chrono::milliseconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      if (pred()) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return pred();
  }

 private:
  void on_status(const hil_idl::RigStatus& s) {
    std::lock_guard<std::mutex> lock(m_);
    events_.push_back({s.process().to_string(), s.state(), s.stamp().frame_seq(), s.deadline_missed(),
                       s.detail().to_string()});
  }
  void on_health(const hil_idl::Health& h) {
    std::lock_guard<std::mutex> lock(m_);
    const std::string p = h.process().to_string();
    health_[p] = h;
    for (const auto& tc : h.deadline_missed_offered()) {
      auto& v = max_deadline_[p + "|w|" + tc.topic().to_string()];
      v = std::max<std::uint64_t>(v, tc.count());
    }
    for (const auto& tc : h.deadline_missed_requested()) {
      auto& v = max_deadline_[p + "|r|" + tc.topic().to_string()];
      v = std::max<std::uint64_t>(v, tc.count());
    }
  }

  mutable std::mutex m_;
  std::vector<StatusEvent> events_;
  std::map<std::string, hil_idl::Health> health_;
  std::map<std::string, std::uint64_t> max_deadline_;
  transport::Participant participant_;
  transport::Reader<hil_idl::RigStatus> status_r_;
  transport::Reader<hil_idl::Health> health_r_;
};

}  // namespace hil::rig::test
