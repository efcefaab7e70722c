#include "observer.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "hil/rig/rig_identity.h"
#include "hil/core/percentile.h"

namespace hil::launch {

LatencyStats latency_stats(std::vector<std::int64_t> ns, std::int64_t period_ns) {
  LatencyStats s;
  s.samples = ns.size();
  if (ns.empty()) return s;
  s.over_period = static_cast<std::size_t>(
      std::count_if(ns.begin(), ns.end(), [period_ns](std::int64_t v) { return v > period_ns; }));
  std::sort(ns.begin(), ns.end());
  auto q = [&](double p) { return static_cast<double>(percentile_of_sorted(ns, p)) * 1e-3; };
  s.p50_us = q(0.50);
  s.p90_us = q(0.90);
  s.p99_us = q(0.99);
  s.p999_us = q(0.999);
  s.max_us = static_cast<double>(ns.back()) * 1e-3;
  s.mean_us = std::accumulate(ns.begin(), ns.end(), 0.0) / static_cast<double>(ns.size()) * 1e-3;
  return s;
}

RigObserver::RigObserver(const rig::RigConfig& rig, Options options)
    : rig_(rig), options_(std::move(options)), expected_(rig.step_count()) {
  transport::Participant* p = nullptr;
  if (options_.collect) {
    recorder_ = std::make_unique<rig::RunRecorder>(rig_.scenario, options_.csv_path);
    rig::RunCollector::Options co;
    co.name = options_.participant_name;
    co.plant_name = options_.plant_name;
    collector_ = std::make_unique<rig::RunCollector>(
        rig_,
        [this](const run::RunRow& row) {
          recorder_->add(row);
          const auto now = std::chrono::steady_clock::now();
          if (rows_.load(std::memory_order_relaxed) == 0) first_row_ = now;
          last_row_ = now;
          last_t_s_.store(row.t_s, std::memory_order_relaxed);
          rows_.fetch_add(1, std::memory_order_relaxed);
        },
        co);
    p = &collector_->participant();
  } else {
    own_participant_ = std::make_unique<transport::Participant>(rig_.participant(options_.participant_name));
    p = own_participant_.get();
  }
  status_r_ = std::make_unique<transport::Reader<hil_idl::RigStatus>>(
      *p, std::string(rig::topic_name(rig::Topic::rig_status)),
      rig::observer_qos(rig_.qos_of(rig::Topic::rig_status), 256),
      [this](const hil_idl::RigStatus& s, const transport::SampleMeta&) {
        std::lock_guard lock(mutex_);
        const std::string name = s.process().to_string();
        // A launcher (ours, or one that refused to start its rig) only watches.
        if (name == options_.participant_name) return;
        const bool ours_by_name = std::any_of(rig_.processes.begin(), rig_.processes.end(),
                                              [&](const rig::ProcessConfig& pc) { return pc.name == name; });
        const bool other_id = !rig::same_launch(s.rig_id(), options_.rig_id);
        if (!ours_by_name || other_id) {
          const std::string key = name + "@" + rig::rig_id_text(s.rig_id());
          if (foreign_.count(key) == 0) {
            foreign_[key] = "process '" + name + "' of " +
                            (s.rig_id() != 0 ? "rig " + rig::rig_id_text(s.rig_id())
                                             : std::string("no launch (started by hand)")) +
                            (ours_by_name ? "" : ", a name this rig does not have");
          }
          return;  // never counted as one of ours
        }
        ProcessReport& r = processes_[name];
        const bool was_safe = r.seen && r.last.state() == hil_idl::PROCESS_SAFE_STATE;
        if (s.state() == hil_idl::PROCESS_SAFE_STATE && !was_safe) {
          ++r.safe_entries;
          r.safe_detail = s.detail().to_string();
        }
        r.last = s;
        r.seen = true;
      });
  command_r_ = std::make_unique<transport::Reader<hil_idl::RigCommand>>(
      *p, std::string(rig::topic_name(rig::Topic::rig_command)), rig_.qos_of(rig::Topic::rig_command),
      [this](const hil_idl::RigCommand& c, const transport::SampleMeta&) {
        if (c.kind() != hil_idl::RIG_CMD_SHUTDOWN) return;
        std::lock_guard lock(mutex_);
        if (!shutdown_seen_.load()) processes_at_end_ = processes_;
        shutdown_reason_ = c.argument().to_string();
        shutdown_seen_.store(true);
      });
  if (options_.loop_latency) {
    latency_ns_.reserve(expected_);
    latency_r_ = std::make_unique<transport::Reader<hil_idl::ValveCommand>>(
        *p, std::string(rig::topic_name(rig::Topic::valve_command)),
        rig::observer_qos(rig_.qos_of(rig::Topic::valve_command)),
        [this](const hil_idl::ValveCommand& c, const transport::SampleMeta& m) {
          const std::int64_t d = m.reception_timestamp_ns - c.stamp().frame_stamp_ns();
          std::lock_guard lock(mutex_);
          latency_ns_.push_back(d);
        });
  }
}

RigObserver::~RigObserver() {
  abort_.store(true);
  if (collector_) collector_->interrupt();
  if (thread_.joinable()) thread_.join();
  latency_r_.reset();
  command_r_.reset();
  status_r_.reset();
  collector_.reset();
  own_participant_.reset();
}

void RigObserver::start() {
  if (!collector_) return;
  thread_ = std::thread([this] {
    // The launcher decides when the run is over (keep_going); the idle
    // timeout only bounds a collector nobody stops.
    collector_->run(std::chrono::hours(24), [this] { return !abort_.load(); });
    done_.store(true);
  });
}

void RigObserver::stop(std::chrono::milliseconds drain) {
  if (stopped_) return;
  stopped_ = true;
  if (collector_) {
    const auto until = std::chrono::steady_clock::now() + drain;
    while (!done_.load() && std::chrono::steady_clock::now() < until) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    abort_.store(true);
    collector_->interrupt();
    if (thread_.joinable()) thread_.join();
    collector_->finish();
    recorder_->close();
  }
}

std::string RigObserver::shutdown_reason() const {
  std::lock_guard lock(mutex_);
  return shutdown_reason_;
}

std::map<std::string, ProcessReport> RigObserver::processes() const {
  std::lock_guard lock(mutex_);
  return processes_;
}

std::map<std::string, ProcessReport> RigObserver::processes_at_end_of_run() const {
  std::lock_guard lock(mutex_);
  return processes_at_end_;
}

rig::CollectorCounts RigObserver::counts() const { return collector_ ? collector_->counts() : rig::CollectorCounts{}; }

metrics::RideSummary RigObserver::summary() const { return recorder_ ? recorder_->summary() : metrics::RideSummary{}; }

std::uint64_t RigObserver::safe_state_entries() const {
  return collector_ ? collector_->safe_state_entries() : 0;
}

double RigObserver::loop_wall_s() const noexcept {
  if (rows_.load() < 2) return 0.0;
  return std::chrono::duration<double>(last_row_ - first_row_).count();
}

bool RigObserver::ready_for_plant() const noexcept {
  return !latency_r_ || latency_r_->matched_writers() >= 1;
}

std::optional<LatencyStats> RigObserver::latency() const {
  if (!latency_r_) return std::nullopt;
  std::lock_guard lock(mutex_);
  return latency_stats(latency_ns_, static_cast<std::int64_t>(std::llround(rig_.period_s() * 1e9)));
}

std::vector<std::string> RigObserver::foreign_rigs() const {
  std::lock_guard lock(mutex_);
  std::vector<std::string> out;
  for (const auto& [key, sentence] : foreign_) out.push_back(sentence);
  return out;
}

}  // namespace hil::launch
