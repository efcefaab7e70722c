#include "hil/rig/run_collector.h"

#include <algorithm>

#include "hil/rig/rig_identity.h"
#include "hil/rig/stats.h"
#include "hil/sim/simulator.h"
#include "hil/transport/convert.h"

namespace hil::rig {

namespace {
constexpr std::uint8_t kTruth = 1;
constexpr std::uint8_t kState = 2;
constexpr std::uint8_t kDemand = 4;
constexpr std::uint8_t kCommand = 8;
constexpr std::uint8_t kAll = kTruth | kState | kDemand | kCommand;

template <Topic t>
std::unique_ptr<transport::Reader<IdlType<t>>> make_reader(transport::Participant& p, const RigConfig& rig,
                                                           std::int32_t depth) {
  return std::make_unique<transport::Reader<IdlType<t>>>(p, std::string(topic_name(t)),
                                                         observer_qos(rig.qos_of(t), depth));
}
}  // namespace

RunCollector::RunCollector(const RigConfig& rig, RowSink sink, Options options)
    : rig_(rig),
      sink_(std::move(sink)),
      options_(std::move(options)),
      expected_(rig.step_count()),
      cascade_(rig.scenario.controller.uses_cascade()),
      tuned_(rig.scenario.controller.uses_tuner()),
      guard_(rig.scenario.controller.gains),
      inbox_(guard_, std::size_t{1} << 16),
      commands_(rig.scenario.plant.actuator.spool_stroke_m, options_.window),
      rig_id_(rig_id_from_environment()) {
  // The row's topics; sensor_frame and road_sample are read but not kept
  // (the row's road comes from the truth): no one waits for this observer on them.
  for (const Topic t : {Topic::plant_truth, Topic::plant_state, Topic::force_demand, Topic::valve_command,
                        Topic::gains}) {
    receipts_.read(t);
  }
  participant_ = std::make_unique<transport::Participant>(rig_.participant(options_.name));
  const std::int32_t d = options_.reader_depth;
  frame_r_ = make_reader<Topic::sensor_frame>(*participant_, rig_, d);
  truth_r_ = make_reader<Topic::plant_truth>(*participant_, rig_, d);
  road_r_ = make_reader<Topic::road_sample>(*participant_, rig_, d);
  state_r_ = make_reader<Topic::plant_state>(*participant_, rig_, d);
  demand_r_ = make_reader<Topic::force_demand>(*participant_, rig_, d);
  command_r_ = make_reader<Topic::valve_command>(*participant_, rig_, d);
  gains_r_ = make_reader<Topic::gains>(*participant_, rig_, d);
  status_r_ = std::make_unique<transport::Reader<hil_idl::RigStatus>>(
      *participant_, std::string(topic_name(Topic::rig_status)), observer_qos(rig_.qos_of(Topic::rig_status), 256));
  status_w_ = std::make_unique<transport::Writer<hil_idl::RigStatus>>(
      *participant_, std::string(topic_name(Topic::rig_status)), rig_.qos_of(Topic::rig_status));
  waiter_ = std::make_unique<transport::Waiter>();
  waiter_->add(*frame_r_);
  waiter_->add(*truth_r_);
  waiter_->add(*road_r_);
  waiter_->add(*state_r_);
  waiter_->add(*demand_r_);
  waiter_->add(*command_r_);
  waiter_->add(*gains_r_);
  waiter_->add(*status_r_);
}

RunCollector::~RunCollector() {
  if (announced_ && !finished_) {
    try {
      announce(hil_idl::PROCESS_STOPPED, "observer done");
    } catch (...) {
    }
  }
  waiter_.reset();
  status_w_.reset();
  frame_r_.reset();
  truth_r_.reset();
  road_r_.reset();
  state_r_.reset();
  demand_r_.reset();
  command_r_.reset();
  gains_r_.reset();
  status_r_.reset();
  participant_.reset();
}

bool RunCollector::wait_matched(std::chrono::nanoseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  auto left = [&] {
    return std::max<std::chrono::nanoseconds>(std::chrono::nanoseconds(0),
                                              deadline - std::chrono::steady_clock::now());
  };
  const bool ok = frame_r_->wait_for_matched(1, left()) && truth_r_->wait_for_matched(1, left()) &&
                  road_r_->wait_for_matched(1, left()) && state_r_->wait_for_matched(1, left()) &&
                  demand_r_->wait_for_matched(1, left()) && command_r_->wait_for_matched(1, left()) &&
                  gains_r_->wait_for_matched(1, left());
  if (ok && !announced_) announce(hil_idl::PROCESS_RUNNING, "observer ready");
  return ok;
}

bool RunCollector::readers_matched() const noexcept {
  return frame_r_->matched_writers() >= 1 && truth_r_->matched_writers() >= 1 && road_r_->matched_writers() >= 1 &&
         state_r_->matched_writers() >= 1 && demand_r_->matched_writers() >= 1 &&
         command_r_->matched_writers() >= 1 && gains_r_->matched_writers() >= 1;
}

void RunCollector::announce(hil_idl::ProcessState state, const char* detail) {
  hil_idl::RigStatus s;
  s.process(options_.name);
  s.rig_id(rig_id_);
  s.state(state);
  s.detail(detail);
  s.cycle_count(counts_.rows);
  s.stamp().frame_seq(next_);
  const FrameCounts r = receipts();
  put_counts(r, s.received_frames());
  status_w_->write(s);
  last_announce_ = std::chrono::steady_clock::now();
  receipt_answers_.published(r, monotonic_ns());
  announced_ = true;
}

template <class Sig>
void RunCollector::put(std::uint64_t seq, std::uint8_t bit, const Sig& value, Sig Partial::*field) {
  if (seq < next_ || finished_) {
    ++counts_.late_samples;
    return;
  }
  Partial& p = partial_[seq];
  if ((p.have & bit) != 0) {
    ++counts_.duplicates;
    return;
  }
  p.*field = value;
  p.have = static_cast<std::uint8_t>(p.have | bit);
  if (p.have == kAll && (!any_complete_ || seq > newest_complete_)) {
    newest_complete_ = seq;
    any_complete_ = true;
  }
}

bool RunCollector::take_all() {
  bool any = false;
  transport::SampleMeta meta;
  {
    hil_idl::SensorFrame s;
    while (frame_r_->take(s, meta)) any = true;  // read so the plant's writer has its observer; not in a row
    hil_idl::RoadSample r;
    while (road_r_->take(r, meta)) any = true;  // the row's road comes from the truth
  }
  {
    hil_idl::PlantTruth s;
    while (truth_r_->take(s, meta)) {
      any = true;
      ++counts_.samples;
      const PlantTruth v = transport::from_idl(s);
      receipts_.on_sample(Topic::plant_truth, meta.writer_guid, meta.sequence_number, v.stamp.frame_seq);
      if (truths_ == 0 || v.stamp.frame_seq > newest_truth_) newest_truth_ = v.stamp.frame_seq;
      ++truths_;
      put(v.stamp.frame_seq, kTruth, v, &Partial::truth);
    }
  }
  {
    hil_idl::PlantState s;
    while (state_r_->take(s, meta)) {
      any = true;
      ++counts_.samples;
      const PlantState v = transport::from_idl(s);
      receipts_.on_sample(Topic::plant_state, meta.writer_guid, meta.sequence_number, v.stamp.frame_seq);
      put(v.stamp.frame_seq, kState, v, &Partial::state);
    }
  }
  {
    hil_idl::ForceDemand s;
    while (demand_r_->take(s, meta)) {
      any = true;
      ++counts_.samples;
      const ForceDemand v = transport::from_idl(s);
      receipts_.on_sample(Topic::force_demand, meta.writer_guid, meta.sequence_number, v.stamp.frame_seq);
      put(v.stamp.frame_seq, kDemand, v, &Partial::demand);
    }
  }
  {
    hil_idl::ValveCommand s;
    while (command_r_->take(s, meta)) {
      any = true;
      ++counts_.samples;
      const ValveCommand v = transport::from_idl(s);
      receipts_.on_sample(Topic::valve_command, meta.writer_guid, meta.sequence_number, v.stamp.frame_seq);
      if (commands_.offer(v, meta.writer_guid, newest_truth_) != InputFault::none) {
        ++counts_.rejected_commands;
        continue;
      }
      put(v.stamp.frame_seq, kCommand, v, &Partial::command);
    }
  }
  {
    hil_idl::Gains s;
    while (gains_r_->take(s, meta)) {
      any = true;
      ++counts_.samples;
      ++counts_.gains_sets;
      receipts_.on_sample(Topic::gains, meta.writer_guid, meta.sequence_number, s.stamp().frame_seq());
      inbox_.push(transport::from_idl(s));
    }
  }
  {
    hil_idl::RigStatus s;
    while (status_r_->take(s, meta)) {
      any = true;
      const bool ours = same_launch(s.rig_id(), rig_id_);
      if (ours && s.state() == hil_idl::PROCESS_STOPPED && !s.sent_frames().empty()) receipt_asked_ = true;
      if (s.process().to_string() != options_.plant_name) continue;
      const bool safe = s.state() == hil_idl::PROCESS_SAFE_STATE;
      if (safe != plant_safe_ && s.state() != hil_idl::PROCESS_STARTING) {
        safe_changes_[s.stamp().frame_seq()] = safe;
        plant_safe_ = safe;
        if (safe) {
          ++safe_entries_;
          commands_.release_owner();  // as the plant does: a restarted valve controller may take over
        }
      }
      if (s.state() == hil_idl::PROCESS_STOPPED) plant_finished_ = true;
    }
  }
  return any;
}

bool RunCollector::complete(std::uint64_t k, const Partial& p) const {
  if (p.have != kAll) return false;
  return !tuned_ || k == 0 || inbox_.have_through(k - 1);
}

void RunCollector::emit(std::uint64_t k, const Partial& p) {
  inbox_.apply_before(k);
  const Gains gains = cascade_ ? guard_.gains() : Gains{};
  run::RunRow row = run::make_row(p.truth, p.state, p.demand, p.command, gains);
  const auto it = safe_changes_.upper_bound(k);
  row.safe_state = (it != safe_changes_.begin() && std::prev(it)->second) ? 1.0 : 0.0;
  ++counts_.rows;
  if (sink_) sink_(row);
}

std::size_t RunCollector::drain() {
  std::size_t n = 0;
  while (next_ < expected_) {
    const auto it = partial_.find(next_);
    if (it != partial_.end() && complete(next_, it->second)) {
      emit(next_, it->second);
      partial_.erase(it);
      ++next_;
      ++n;
      continue;
    }
    if (any_complete_ && newest_complete_ >= next_ + options_.window) {
      if (it != partial_.end()) partial_.erase(it);
      ++counts_.incomplete_rows;
      inbox_.apply_before(next_);
      ++next_;
      continue;
    }
    break;
  }
  return n;
}

std::size_t RunCollector::poll(std::chrono::nanoseconds timeout) {
  if (finished_) return 0;
  // Announced once the readers matched, and again every 0.5 s until the
  // first frame arrives (one status may miss a plant that matches late).
  if (truths_ == 0 && readers_matched()) {
    const auto now = std::chrono::steady_clock::now();
    if (!announced_ || now - last_announce_ > std::chrono::milliseconds(500)) {
      announce(hil_idl::PROCESS_RUNNING, "observer ready");
      last_announce_ = now;
    }
  }
  if (!take_all()) {
    waiter_->wait(timeout);
    take_all();
  }
  // Receipts for processes that are stopping (ReceiptAnswers).
  if (announced_ && receipt_answers_.due(receipt_asked_, monotonic_ns(),
                                         [this] { return receipts(); })) {
    announce(hil_idl::PROCESS_RUNNING, "observer ready");
  }
  receipt_asked_ = false;
  return drain();
}

FrameCounts RunCollector::receipts() noexcept {
  receipts_.on_lost(Topic::plant_truth, truth_r_->counters().samples_lost);
  receipts_.on_lost(Topic::plant_state, state_r_->counters().samples_lost);
  receipts_.on_lost(Topic::force_demand, demand_r_->counters().samples_lost);
  receipts_.on_lost(Topic::valve_command, command_r_->counters().samples_lost);
  receipts_.on_lost(Topic::gains, gains_r_->counters().samples_lost);
  return receipts_.receipts();
}

bool RunCollector::run(std::chrono::nanoseconds idle_timeout, const std::function<bool()>& keep_going) {
  using Clock = std::chrono::steady_clock;
  auto last_data = Clock::now();
  std::uint64_t seen = counts_.samples;
  while (!finished_ && next_ < expected_) {
    if (keep_going && !keep_going()) break;
    poll(std::chrono::milliseconds(50));
    const auto now = Clock::now();
    if (counts_.samples != seen) {
      seen = counts_.samples;
      last_data = now;
    }
    // After the plant's end: as long as samples still arrive (a collector
    // that lags catches up), then drain_after_finish of silence.
    if (plant_finished_ && now - last_data > options_.drain_after_finish) break;
    if (now - last_data > idle_timeout) break;
  }
  finish();
  return counts_.rows == expected_;
}

void RunCollector::finish() {
  if (finished_) return;
  take_all();
  drain();
  for (; next_ < expected_; ++next_) {
    const auto it = partial_.find(next_);
    if (it != partial_.end() && complete(next_, it->second)) {
      emit(next_, it->second);
    } else {
      ++counts_.incomplete_rows;
      inbox_.apply_before(next_);
    }
  }
  partial_.clear();
  finished_ = true;
  // Done reading: no stopping process waits for this observer any more.
  if (announced_) announce(hil_idl::PROCESS_STOPPED, "observer done");
}

void RunCollector::interrupt() { waiter_->interrupt(); }

RunRecorder::RunRecorder(const config::Scenario& scenario, const std::string& csv_path)
    : metrics_(sim::metrics_params_for(scenario)), static_load_n_(scenario.plant.vehicle.static_tyre_load_n()) {
  if (!csv_path.empty()) csv_ = std::make_unique<run::RunCsvWriter>(csv_path);
}

void RunRecorder::add(const run::RunRow& row) {
  if (csv_) csv_->write(row);
  sim::add_row(metrics_, row, static_load_n_);
  ++rows_;
}

void RunRecorder::close() {
  if (csv_) csv_->close();
}

}  // namespace hil::rig
