#include "hil/rig/service_runtime.h"
#include "hil/rig/rig_identity.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <iostream>
#include <set>
#include <thread>

#include "hil/app/app.h"
#include "hil/app/exit_deadline.h"
#include "hil/transport/shm_sweep.h"
#include "hil/rig/realtime.h"

namespace hil::rig {

namespace {

void copy_detail(char (&dst)[256], const char* src) noexcept {
  std::size_t i = 0;
  for (; src != nullptr && src[i] != '\0' && i + 1 < sizeof(dst); ++i) dst[i] = src[i];
  dst[i] = '\0';
}

const char* state_name(hil_idl::ProcessState s) noexcept {
  return transport::to_string(s).data();  // the transport's names are string literals
}

}  // namespace

ServiceRuntime::ServiceRuntime(Role role, std::string summary)
    : role_(role), summary_(std::move(summary)), cli_(summary_) {
  name_ = std::string(role_name(role));
  cli_.add_option("--rig", rig_path_, "rig file (YAML), e.g. configs/rigs/default.yaml")->required();
  cli_.add_option("--set", sets_,
                  "override a rig key (--set mode=realtime) or a scenario key (--set scenario.duration=2); "
                  "repeatable");
  cli_.add_option("--name", name_, "process name (participant, RigStatus, Health)")->capture_default_str();
  cli_.add_option("--log-level", log_level_, hil::app::kLogLevels)->capture_default_str();
}

ServiceRuntime::~ServiceRuntime() {
  endpoints_.clear();
  participant_.reset();
}

int ServiceRuntime::main(int argc, char** argv, const Body& body) {
  try {
    cli_.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return cli_.exit(e) == 0 ? 0 : 2;
  }
  const std::string prog = "hil-" + name_;
  try {
    hil::app::setup_logging(name_, log_level_);
    hil::app::install_stop_handlers();
    setup(sets_);
  } catch (const ConfigError& e) {
    std::cerr << prog << ": error:\n" << e.what() << (std::string(e.what()).ends_with("\n") ? "" : "\n");
    return 2;
  } catch (const std::exception& e) {
    std::cerr << prog << ": error: " << e.what() << "\n";
    return 2;
  }
  int rc = 1;
  try {
    rc = body(*this);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    stop_reason_ = std::string("error: ") + e.what();
    rc = 1;
  }
  // The receipts' source lives in the body (hil record's recorder): gone now,
  // and a stopped observer owes no receipts.
  receipts_ = nullptr;
  try {
    stop_and_drain();
  } catch (const std::exception& e) {
    spdlog::error("final status: {}", e.what());
  }
  report_write_failures();
  watchdog_.reset();
  {
    // Bounded (exit_deadline.h): Fast DDS 2.9.1 can hang deleting a writer
    // that a reader never acknowledged.
    hil::app::ExitDeadline deadline(
        std::chrono::seconds(2), rc,
        "Fast DDS's teardown of this process's endpoints (a reader that never acknowledged holds a writer: "
        "docs/architecture.md, \"Shutdown receipts\")",
        [] {
          const auto removed = transport::ShmSweep::remove_own_families();
          spdlog::info("removed this process's {} Fast DDS files from /dev/shm", removed.size());
        });
    endpoints_.clear();
    tracked_.clear();
    participant_.reset();
  }
  // The last process out of the domain removes the port files that a peer
  // which had to exit without its teardown left to no one.
  (void)transport::ShmSweep(rig_.domain_id).remove_dead_ports();
  spdlog::info("stopped ({})", stop_reason().empty() ? "done" : stop_reason());
  return rc;
}

void ServiceRuntime::setup(const std::vector<std::string>& sets) {
  rig_ = load_rig(rig_path_, sets);
  spdlog::info("rig '{}' ({}), scenario '{}', {} mode, domain {}, {} steps at {} Hz", rig_.name, rig_.source,
               rig_.scenario.name, to_string(rig_.mode), rig_.domain_id, rig_.step_count(),
               rig_.scenario.sim.rate_hz);
  participant_ = std::make_unique<transport::Participant>(rig_.participant(name_));

  auto status = std::make_unique<Holder<transport::Writer<hil_idl::RigStatus>>>(
      *participant_, std::string(topic_name(Topic::rig_status)), rig_.qos_of(Topic::rig_status));
  status_writer_ = &status->endpoint;
  track_writer(Topic::rig_status, &status_writer_->core(), 0);
  endpoints_.push_back(std::move(status));

  auto health = std::make_unique<Holder<transport::Writer<hil_idl::Health>>>(
      *participant_, std::string(topic_name(Topic::health)), rig_.qos_of(Topic::health));
  health_writer_ = &health->endpoint;
  track_writer(Topic::health, &health_writer_->core(), 0);
  endpoints_.push_back(std::move(health));

  auto commands = std::make_unique<Holder<transport::Reader<hil_idl::RigCommand>>>(
      *participant_, std::string(topic_name(Topic::rig_command)), rig_.qos_of(Topic::rig_command));
  command_reader_ = &commands->endpoint;
  track_reader(Topic::rig_command, &command_reader_->core(), 0);
  endpoints_.push_back(std::move(commands));

  if (role_ == Role::plant) {
    auto cw = std::make_unique<Holder<transport::Writer<hil_idl::RigCommand>>>(
        *participant_, std::string(topic_name(Topic::rig_command)), rig_.qos_of(Topic::rig_command));
    command_writer_ = &cw->endpoint;
    track_writer(Topic::rig_command, &command_writer_->core(), 0);
    endpoints_.push_back(std::move(cw));
  }
  // Every process reads the rig's RigStatus: the plant for its start
  // handshake and its SHUTDOWN's acknowledgements, every writer for the
  // observers' receipts before it exits, observers for receipt requests.
  auto sr = std::make_unique<Holder<transport::Reader<hil_idl::RigStatus>>>(
      *participant_, std::string(topic_name(Topic::rig_status)), rig_.qos_of(Topic::rig_status));
  peer_status_reader_ = &sr->endpoint;
  track_reader(Topic::rig_status, &peer_status_reader_->core(), 0);
  endpoints_.push_back(std::move(sr));

  status_.process(name_);
  status_.rig_id(rig_id_from_environment());
  peers_ = PeerTable(status_.rig_id());
  health_.process(name_);
  proc_last_ = read_proc_self();
  set_state(hil_idl::PROCESS_STARTING, "waiting for peers");
  publish_status();
}

void ServiceRuntime::track_writer(Topic t, const transport::detail::WriterCore* w, std::int32_t expected) {
  tracked_.push_back({t, w, nullptr, expected});
}

void ServiceRuntime::track_reader(Topic t, const transport::detail::ReaderCore* r, std::int32_t expected) {
  tracked_.push_back({t, nullptr, r, expected});
}

void ServiceRuntime::watch_commands(transport::Waiter& waiter) const { waiter.add(*command_reader_); }

bool ServiceRuntime::announce_ready() {
  const auto deadline = std::chrono::steady_clock::now() + seconds(rig_.timing.match_timeout_s);
  bool all = true;
  // A writer counts only the readers of the rig's members (participants that
  // published a RigStatus of this rig: its processes and observers), so a
  // foreign reader that matched first (a hil monitor started before the rig)
  // does not let it start before an observer it waits for has matched.
  const auto have = [this](const Tracked& t) {
    return t.writer ? peers_.member_readers(t.writer->matched_reader_guids()) : t.reader->matched_writers();
  };
  for (const auto& t : tracked_) {
    if (t.expected <= 0) continue;
    bool ok = false;
    while (!ok && running()) {
      const auto left = deadline - std::chrono::steady_clock::now();
      const auto slice = std::min<std::chrono::nanoseconds>(std::chrono::milliseconds(t.writer ? 10 : 100),
                                                            std::max<std::chrono::nanoseconds>(left, {}));
      if (t.writer) {
        take_peer_statuses();
        ok = have(t) >= t.expected;
        if (!ok) std::this_thread::sleep_for(slice);
      } else {
        ok = t.reader->wait_for_matched(t.expected, slice);
      }
      if (std::chrono::steady_clock::now() >= deadline) break;
      housekeeping();
    }
    if (!ok) {
      all = false;
      const std::int32_t have_now = have(t);
      spdlog::warn("{} of {}: {} of {} expected {} matched after {} s; continuing without them",
                   t.writer ? "writer" : "reader", topic_name(t.topic), have_now, t.expected,
                   t.writer ? "readers" : "writers", rig_.timing.match_timeout_s);
    }
    if (!running()) return false;
  }
  set_state(hil_idl::PROCESS_RUNNING, "ready");
  publish_status();
  spdlog::info("ready: every endpoint matched{}", all ? "" : " (some peers missing, see above)");
  return all;
}

bool ServiceRuntime::wait_for_peers_ready() {
  if (role_ != Role::plant) return true;
  // Every RigStatus goes through take_peer_statuses() into peers_ (one
  // reader, one table: the handshake, the receipts and the start phase's
  // membership all read it), so none is consumed here behind its back.
  std::set<std::string> missing(rig_.timing.wait_for.begin(), rig_.timing.wait_for.end());
  missing.erase(name_);
  std::set<std::string> observers;
  std::set<std::string> foreign_logged;
  const std::size_t want_observers = static_cast<std::size_t>(std::max(0, rig_.timing.observers));
  const auto deadline = std::chrono::steady_clock::now() + seconds(rig_.timing.match_timeout_s);
  const auto update = [&] {
    for (auto it = missing.begin(); it != missing.end();) {
      if (peers_.ready(*it)) {
        spdlog::info("peer '{}' ready", *it);
        it = missing.erase(it);
      } else {
        ++it;
      }
    }
    for (const auto& o : peers_.ready_observers()) {
      if (observers.insert(o).second) spdlog::info("observer '{}' ready", o);
    }
    // Another launch's process or observer on this domain is not a peer of
    // ours, whatever its name (rig_identity.h; the launcher names it).
    for (const auto& f : peers_.foreign()) {
      if (foreign_logged.insert(f).second) spdlog::warn("RigStatus of '{}' of another rig on this domain: not a peer", f);
    }
  };
  auto done = [&] { return missing.empty() && observers.size() >= want_observers; };
  take_peer_statuses();
  update();
  while (!done() && running() && std::chrono::steady_clock::now() < deadline) {
    hil_idl::RigStatus s;
    transport::SampleMeta meta;
    if (peer_status_reader_->wait_take(s, meta, std::chrono::milliseconds(100)) && s.process().to_string() != name_) {
      peers_.observe(s, transport::prefix_of(meta.writer_guid));
    }
    take_peer_statuses();
    update();
    housekeeping();
  }
  if (done()) return true;
  std::string list;
  for (const auto& m : missing) list += (list.empty() ? "" : ", ") + m;
  if (running()) {
    spdlog::error("not ready after {} s: {}{}{} of {} observer(s) (timing.wait_for, timing.observers in {})",
                  rig_.timing.match_timeout_s, list, list.empty() ? "" : "; ", observers.size(), want_observers,
                  rig_.source);
  }
  return false;
}

void ServiceRuntime::enter_realtime() {
  int cpu = rig_.realtime.cpu;
  if (const ProcessConfig* p = rig_.process(name_); p != nullptr && p->cpu >= 0) cpu = p->cpu;
  const RealtimeReport r = apply_realtime(rig_.realtime, cpu);
  for (const auto& line : r.applied) spdlog::info("real-time: {}", line);
  for (const auto& line : r.warnings) spdlog::warn("real-time: {}", line);
  if (r.fifo_applied) {
    spdlog::info("real-time: {}", rt_throttling_text());
    if (rig_.realtime.cpu_budget > 0.0) {
      watchdog_ = std::make_unique<CpuWatchdog>(
          CpuWatchdog::Options{rig_.realtime.cpu_budget, rig_.realtime.cpu_budget_window_s, 99});
      spdlog::info("real-time: CPU watchdog: a real-time thread that runs more than {} % of {} s is demoted to "
                   "SCHED_OTHER (realtime.cpu_budget, cpu_budget_window_s)",
                   rig_.realtime.cpu_budget * 100.0, rig_.realtime.cpu_budget_window_s);
    }
  }
}

std::string ServiceRuntime::stop_reason() const {
  if (!stop_reason_.empty()) return stop_reason_;
  if (hil::app::stop_signal() != 0) return "signal " + std::to_string(hil::app::stop_signal());
  return "";
}

bool ServiceRuntime::running() const noexcept { return !hil::app::stop_requested() && !stop_command_; }

void ServiceRuntime::set_state(hil_idl::ProcessState state, const char* detail) noexcept {
  if (state != base_state_ || std::strncmp(detail_, detail != nullptr ? detail : "", sizeof(detail_)) != 0) {
    base_state_ = state;
    copy_detail(detail_, detail);
    detail_changed_ = true;
  }
}

hil_idl::ProcessState ServiceRuntime::effective_state() const noexcept {
  if (base_state_ == hil_idl::PROCESS_RUNNING && degraded_) return hil_idl::PROCESS_DEGRADED;
  return base_state_;
}

void ServiceRuntime::take_commands() {
  hil_idl::RigCommand c;
  while (command_reader_->take(c)) {
    const std::string target = c.target().to_string();
    if (!target.empty() && target != name_) continue;
    last_command_seq_ = c.command_seq();
    switch (c.kind()) {
      case hil_idl::RIG_CMD_STOP:
      case hil_idl::RIG_CMD_SHUTDOWN:
        if (!stop_command_) {
          stop_command_ = true;
          stop_reason_ = std::string(transport::to_string(c.kind())) +
                         (c.argument().size() > 0 ? " (" + c.argument().to_string() + ")" : std::string());
          spdlog::info("rig command: {}", stop_reason_);
        }
        break;
      default:
        spdlog::warn("rig command {} not supported by this process: ignored", transport::to_string(c.kind()));
        break;
    }
  }
}

bool ServiceRuntime::take_peer_statuses() {
  bool asked = false;
  hil_idl::RigStatus s;
  transport::SampleMeta meta;
  while (peer_status_reader_->take(s, meta)) {
    if (s.process().to_string() != name_) asked = peers_.observe(s, transport::prefix_of(meta.writer_guid)) || asked;
  }
  return asked;
}

void ServiceRuntime::housekeeping() {
  take_commands();
  const std::int64_t now = monotonic_ns();
  const bool period = now >= next_status_ns_;
  if (receipts_) {
    // An observer answers stopping processes (ReceiptAnswers).
    const bool asked = take_peer_statuses();
    if (receipt_answers_.due(asked, now, receipts_)) detail_changed_ = true;  // publish_status() below
  } else if (period) {
    take_peer_statuses();
  }
  if (period) {
    const std::uint64_t demotions = watchdog_ ? watchdog_->demotions() : 0;
    if (demotions != demotions_seen_) {
      demotions_seen_ = demotions;
      spdlog::warn("CPU watchdog: {} thread(s) demoted so far; last: {}", demotions, watchdog_->last_demotion());
    }
    const std::uint64_t mark = stats_.rejected_inputs + stats_.stale_inputs + stats_.skipped_frames + stats_.missed +
                               stats_.held_cycles + demotions;
    degraded_ = mark != degraded_mark_;
    degraded_mark_ = mark;
  }
  const hil_idl::ProcessState eff = effective_state();
  if (eff != published_state_ || detail_changed_) {
    if (eff != published_state_) {
      const auto level = (eff == hil_idl::PROCESS_SAFE_STATE || eff == hil_idl::PROCESS_DEGRADED)
                             ? spdlog::level::warn
                             : spdlog::level::info;
      spdlog::log(level, "state {} -> {}{}{}", state_name(published_state_), state_name(eff),
                  detail_[0] != '\0' ? ": " : "", detail_);
    }
    publish_status();
  } else if (period) {
    publish_status();
  }
  if (period) {
    publish_health(now);
    report_write_failures();
    for (const auto& r : reporters_) r();
    const std::int64_t p = static_cast<std::int64_t>(rig_.timing.status_period_s * 1e9);
    next_status_ns_ = (next_status_ns_ == 0 || now - next_status_ns_ > p) ? now + p : next_status_ns_ + p;
  }
}

void ServiceRuntime::report_write_failures() {
  for (auto& t : tracked_) {
    if (!t.writer) continue;
    const std::uint64_t total = t.writer->counters().write_failures;
    if (total == t.reported_write_failures) continue;
    spdlog::error("writer of {}: DDS refused {} write(s) since the last report ({} in total): its readers never "
                  "get those samples",
                  topic_name(t.topic), total - t.reported_write_failures, total);
    t.reported_write_failures = total;
  }
}

void ServiceRuntime::publish_status() {
  const hil_idl::ProcessState eff = effective_state();
  std::uint64_t deadline = 0;
  std::uint64_t lost = 0;
  for (const auto& t : tracked_) {
    if (t.writer) {
      deadline += t.writer->counters().offered_deadline_missed;
    } else {
      const auto c = t.reader->counters();
      deadline += c.requested_deadline_missed;
      lost += c.samples_lost;
    }
  }
  status_.stamp().frame_seq(stats_.last.frame_seq);
  status_.stamp().frame_stamp_ns(stats_.last.frame_stamp_ns);
  status_.state(eff);
  status_.cycle_count(stats_.cycles);
  status_.last_command_seq(last_command_seq_);
  status_.deadline_missed(deadline);
  status_.samples_lost(lost);
  status_.rejected_inputs(stats_.rejected_inputs);
  status_.held_cycles(stats_.held_cycles + stats_.missed);
  status_.cpu_demotions(watchdog_ ? watchdog_->demotions() : 0);
  status_.detail(detail_);
  if (receipts_) {
    const FrameCounts receipts = receipts_();
    receipt_answers_.published(receipts, monotonic_ns());
    put_counts(receipts, status_.received_frames());
  }
  status_writer_->write(status_);
  published_state_ = eff;
  detail_changed_ = false;
}

void ServiceRuntime::publish_health(std::int64_t now_ns) {
  (void)now_ns;
  std::size_t nw = 0;
  std::size_t nr = 0;
  for (const auto& t : tracked_) (t.writer ? nw : nr)++;
  auto& offered = health_.deadline_missed_offered();
  auto& requested = health_.deadline_missed_requested();
  const std::size_t max_topics = hil_idl::HEALTH_MAX_TOPICS;
  if (offered.size() != std::min(nw, max_topics) || requested.size() != std::min(nr, max_topics)) {
    offered.clear();
    requested.clear();
    for (const auto& t : tracked_) {
      auto& seq = t.writer ? offered : requested;
      if (seq.size() >= max_topics) continue;
      hil_idl::TopicCount tc;
      tc.topic(std::string(topic_name(t.topic)));
      seq.push_back(tc);
    }
  }
  std::size_t iw = 0;
  std::size_t ir = 0;
  std::uint64_t liveliness = 0;
  std::uint64_t lost = 0;
  for (const auto& t : tracked_) {
    if (t.writer) {
      if (iw < offered.size()) offered[iw++].count(t.writer->counters().offered_deadline_missed);
    } else {
      const auto c = t.reader->counters();
      if (ir < requested.size()) requested[ir++].count(c.requested_deadline_missed);
      liveliness += c.liveliness_changed;
      lost += c.samples_lost;
    }
  }
  const ProcSample proc = read_proc_self();
  health_.stamp().frame_seq(stats_.last.frame_seq);
  health_.stamp().frame_stamp_ns(stats_.last.frame_stamp_ns);
  health_.state(effective_state());
  health_.cycle_count(stats_.cycles);
  health_.liveliness_changes(liveliness);
  health_.samples_lost(lost);
  health_.rejected_inputs(stats_.rejected_inputs);
  static_assert(kInputFaultCount <= hil_idl::HEALTH_MAX_REASONS, "Health carries every InputFault code");
  auto& by_reason = health_.rejected_by_reason();
  by_reason.resize(kInputFaultCount);  // allocates once (first Health), then reuses
  for (std::size_t i = 0; i < kInputFaultCount; ++i) by_reason[i] = stats_.rejected_by_fault[i];
  health_.last_rejection(static_cast<std::uint32_t>(stats_.last_rejection));
  static_assert(ingest::kPlausibilityCheckCount <= hil_idl::HEALTH_MAX_REASONS, "Health carries every check");
  if (stats_.last_detection != ingest::PlausibilityCheck::none) {
    auto& by_check = health_.detected_by_check();
    by_check.resize(ingest::kPlausibilityCheckCount);
    for (std::size_t i = 0; i < ingest::kPlausibilityCheckCount; ++i) by_check[i] = stats_.detected_by_check[i];
  }
  health_.last_detection(static_cast<std::uint32_t>(stats_.last_detection));
  health_.compute_p50_ns(stats_.compute.percentile(0.50));
  health_.compute_p99_ns(stats_.compute.percentile(0.99));
  health_.compute_max_ns(stats_.compute.max());
  health_.cpu_percent(cpu_percent(proc_last_, proc));
  health_.rss_bytes(proc.rss_bytes);
  proc_last_ = proc;
  stats_.compute.clear();
  health_writer_->write(health_);
}

void ServiceRuntime::broadcast_shutdown(const std::string& why) {
  if (command_writer_ == nullptr) return;
  command_.stamp().frame_seq(stats_.last.frame_seq);
  command_.stamp().frame_stamp_ns(stats_.last.frame_stamp_ns);
  command_.command_seq(++command_seq_);
  command_.kind(hil_idl::RIG_CMD_SHUTDOWN);
  command_.target("");
  command_.argument(why);
  command_writer_->write(command_);
  // Acknowledged by each peer's RigStatus, not by DDS: a reader that is not
  // the rig's (and may never acknowledge) must not hold the end of the run.
  std::vector<std::string> peers;
  for (const auto& p : rig_.timing.wait_for) {
    if (p != name_) peers.push_back(p);
  }
  const std::uint64_t seq = command_.command_seq();
  if (!observe_peers_until(kShutdownBudget, [&] { return peers_.unacknowledged(peers, seq).empty(); })) {
    std::string list;
    for (const auto& m : peers_.unacknowledged(peers, seq)) list += (list.empty() ? "" : ", ") + m;
    spdlog::warn("rig command shutdown not acknowledged within {} s by: {} (stopped or unreachable)",
                 kShutdownBudget.count(), list);
  }
}

bool ServiceRuntime::observe_peers_until(std::chrono::seconds budget, const std::function<bool()>& settled) {
  const auto deadline = std::chrono::steady_clock::now() + budget;
  hil_idl::RigStatus s;
  transport::SampleMeta meta;
  while (!settled() && std::chrono::steady_clock::now() < deadline) {
    if (peer_status_reader_->wait_take(s, meta, std::chrono::milliseconds(10)) && s.process().to_string() != name_) {
      peers_.observe(s, transport::prefix_of(meta.writer_guid));
    }
  }
  return settled();
}

void ServiceRuntime::stop_and_drain() {
  if (!participant_ || status_writer_ == nullptr) return;
  // Observers (the collector, a recorder) are outside the loop and may lag
  // behind it on a loaded machine; a sample they lost in transport is sent
  // again only while its writer exists. So the final status lists what was
  // sent, and the writers stay until every observer's receipt covers it,
  // within one budget (a dead observer must not hold the shutdown: the
  // launcher's grace is 5 s and the plant has already waited up to 2 s for
  // its SHUTDOWN to be acknowledged). Readers without receipts are not waited for.
  FrameCounts sent{};
  bool any = false;
  for (const Tracked& t : tracked_) {
    if (t.writer == nullptr || !info(t.topic).data) continue;
    auto& n = sent[static_cast<std::size_t>(t.topic)];
    n = std::max(n, t.writer->frames_sent());
    any = any || n > 0;
  }
  if (watchdog_) {
    spdlog::info("CPU watchdog: largest share of a {} s window by a real-time thread {:.0f} %, {} demoted{}",
                 rig_.realtime.cpu_budget_window_s, watchdog_->max_share() * 100.0, watchdog_->demotions(),
                 watchdog_->realtime() ? "" : " (the watchdog ran without SCHED_FIFO: it could not preempt a spin)");
  }
  const std::string why = stop_reason();
  set_state(hil_idl::PROCESS_STOPPED, why.empty() ? detail_ : why.c_str());
  if (any) {
    put_counts(sent, status_.sent_frames());
  } else {
    status_.sent_frames().clear();
  }
  publish_status();
  if (any) wait_for_receipts(sent);
  // The final status itself (the plant's SHUTDOWN acknowledgement, the
  // launcher's last word on this process) gets the repair window of a lost
  // sample, three heartbeats, whoever its readers are: at most 0.3 s, usually
  // over the moment every reader has acknowledged it.
  (void)status_writer_->core().wait_for_acknowledgments(std::chrono::milliseconds(300));
}

void ServiceRuntime::wait_for_receipts(const FrameCounts& sent) {
  take_peer_statuses();
  (void)observe_peers_until(kShutdownBudget, [&] { return peers_.missing_receipts(sent).empty(); });
  for (const auto& m : peers_.missing_receipts(sent)) {
    spdlog::warn("observer '{}' has {} of {} frames of {} after the {} s shutdown budget (it died or stalls; "
                 "it may miss the last samples)",
                 m.observer, m.received, m.sent, topic_name(m.topic), kShutdownBudget.count());
  }
}

}  // namespace hil::rig
