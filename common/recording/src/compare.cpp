#include "hil/recording/compare.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <limits>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "hil/recording/cdr.h"
#include "hil/rig/rig_config.h"
#include "hil/rig/topics.h"
#include "hil/transport/reader.h"
#include "hil/transport/writer.h"

namespace hil::recording {

namespace {

using Clock = std::chrono::steady_clock;

std::string num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

std::string value_text(const Field& f) { return f.kind == Field::Kind::text ? f.s : f.csv(); }

const Tolerance& tolerance_for(const std::string& topic, const std::string& field, const CompareOptions& o) {
  if (auto it = o.tolerances.find(topic + ":" + field); it != o.tolerances.end()) return it->second;
  if (auto it = o.tolerances.find(field); it != o.tolerances.end()) return it->second;
  return o.default_tolerance;
}

bool ignored(const std::string& topic, const std::string& field, const CompareOptions& o) {
  for (const auto& i : o.ignore) {
    if (i == field || i == topic + ":" + field) return true;
  }
  return false;
}

/// Collects the controller's outputs per frame (DDS listener thread -> main thread).
class OutputSink final : public SampleSink {
 public:
  explicit OutputSink(std::size_t topics) : frames_(topics) {}
  void on_sample(std::uint16_t topic, const transport::SampleMeta&, std::optional<std::uint64_t> frame,
                 std::span<const std::uint8_t> cdr) noexcept override {
    if (!frame) return;
    try {
      std::lock_guard<std::mutex> lock(mutex_);
      frames_[topic].emplace(*frame, std::vector<std::uint8_t>(cdr.begin(), cdr.end()));
    } catch (...) {
    }
    cv_.notify_all();
  }
  /// Waits until every topic has frame k. @return false on timeout
  bool wait(std::uint64_t k, std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_for(lock, timeout, [&] {
      for (const auto& f : frames_) {
        if (!f.count(k)) return false;
      }
      return true;
    });
  }
  std::vector<std::uint8_t> take(std::size_t topic, std::uint64_t k) {
    std::lock_guard<std::mutex> lock(mutex_);
    auto& m = frames_[topic];
    auto it = m.find(k);
    if (it == m.end()) return {};
    std::vector<std::uint8_t> v = std::move(it->second);
    m.erase(m.begin(), std::next(it));
    return v;
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<std::map<std::uint64_t, std::vector<std::uint8_t>>> frames_;
};

transport::QosConfig qos_of(const TopicRecord& t, const rig::RigConfig* rig) {
  if (rig != nullptr) {
    for (const auto& info : rig::kTopics) {
      if (info.name == t.name) return rig->qos_of(info.topic);
    }
  }
  return qos_from_json(nlohmann::json::parse(t.qos_json));
}

}  // namespace

Tolerance parse_tolerance(const std::string& text) {
  Tolerance t;
  const auto colon = text.find(':');
  try {
    std::size_t used = 0;
    const std::string a = text.substr(0, colon);
    t.abs = std::stod(a, &used);
    if (used != a.size()) throw std::invalid_argument("");
    if (colon != std::string::npos) {
      const std::string r = text.substr(colon + 1);
      t.rel = std::stod(r, &used);
      if (used != r.size()) throw std::invalid_argument("");
    }
  } catch (const std::exception&) {
    throw std::invalid_argument("tolerance '" + text + "': expected ABS or ABS:REL (numbers, e.g. 1e-6:1e-9)");
  }
  if (!(t.abs >= 0) || !(t.rel >= 0)) throw std::invalid_argument("tolerance '" + text + "': must be >= 0");
  return t;
}

double FieldDiff::excess() const noexcept {
  if (allowed > 0) return diff / allowed;
  return diff > 0 ? std::numeric_limits<double>::infinity() : 0.0;
}

void compare_fields(const std::string& topic, std::uint64_t frame, const std::vector<Field>& recorded,
                    const std::vector<Field>& replayed, const CompareOptions& options, CompareReport& report) {
  for (const auto& r : recorded) {
    if (ignored(topic, r.name, options)) continue;
    const Field* p = nullptr;
    for (const auto& q : replayed) {
      if (q.name == r.name) {
        p = &q;
        break;
      }
    }
    auto& sum = report.fields[topic + ":" + r.name];
    ++sum.compared;
    ++report.fields_compared;
    FieldDiff d;
    d.topic = topic;
    d.field = r.name;
    d.frame = frame;
    d.recorded = value_text(r);
    bool ok = true;
    if (p == nullptr) {
      d.replayed = "<absent>";
      d.diff = std::numeric_limits<double>::infinity();
      ok = false;
    } else {
      d.replayed = value_text(*p);
      if (r.kind == Field::Kind::text || p->kind == Field::Kind::text) {
        ok = r.kind == p->kind && r.s == p->s;
        d.diff = ok ? 0.0 : std::numeric_limits<double>::infinity();
      } else {
        const double a = r.as_double(), b = p->as_double();
        const Tolerance& t = tolerance_for(topic, r.name, options);
        d.allowed = t.abs + t.rel * std::abs(a);
        if (std::isnan(a) || std::isnan(b)) {
          ok = std::isnan(a) && std::isnan(b);
          d.diff = ok ? 0.0 : std::numeric_limits<double>::infinity();
        } else if (a == b) {  // also equal infinities
          d.diff = 0.0;
        } else {
          d.diff = std::abs(b - a);
          ok = d.diff <= d.allowed;
        }
        if (std::isfinite(d.diff)) sum.max_diff = std::max(sum.max_diff, d.diff);
        if (!std::isfinite(d.diff)) sum.max_diff = d.diff;
      }
    }
    if (!ok) {
      ++sum.failed;
      ++report.fields_failed;
      if (!report.first || frame < report.first->frame) report.first = d;
      if (!report.largest || d.excess() > report.largest->excess()) report.largest = d;
    }
  }
}

std::string CompareReport::text() const {
  std::ostringstream os;
  auto join = [](const std::vector<std::string>& v) {
    std::string s;
    for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
    return s;
  };
  os << "compare: " << (pass ? "PASS" : "FAIL") << "  (controller under test: " << target << "; outputs "
     << join(outputs) << " from inputs " << join(inputs) << ")\n";
  if (!error.empty()) os << "error: " << error << "\n";
  os << "frames: " << frames_compared << " compared, " << frames_missing << " without an output, of "
     << frames_expected << " recorded; " << inputs_published << " inputs published\n";
  os << "fields: " << fields_compared << " compared, " << fields_failed << " over tolerance\n";
  auto describe = [&](const char* what, const FieldDiff& d) {
    os << what << ": frame " << d.frame << ", " << d.topic << " " << d.field << ": recorded " << d.recorded
       << ", replayed " << d.replayed << " (|diff| " << num(d.diff) << " > allowed " << num(d.allowed) << ")\n";
  };
  if (first) describe("first difference", *first);
  if (largest) describe("largest difference", *largest);
  bool header = false;
  for (const auto& [name, s] : fields) {
    if (s.failed == 0 && s.max_diff == 0.0) continue;
    if (!header) {
      os << "per field (max |diff|, frames over tolerance):\n";
      header = true;
    }
    os << "  " << name << ": " << num(s.max_diff) << ", " << s.failed << " of " << s.compared << "\n";
  }
  return os.str();
}

nlohmann::json CompareReport::json() const {
  nlohmann::json j;
  j["pass"] = pass;
  j["target"] = target;
  j["inputs"] = inputs;
  j["outputs"] = outputs;
  j["inputs_published"] = inputs_published;
  j["frames_expected"] = frames_expected;
  j["frames_compared"] = frames_compared;
  j["frames_missing"] = frames_missing;
  j["fields_compared"] = fields_compared;
  j["fields_failed"] = fields_failed;
  j["error"] = error;
  j["wall_s"] = wall_s;
  auto d = [](const FieldDiff& f) {
    return nlohmann::json{{"topic", f.topic},       {"field", f.field}, {"frame", f.frame},
                          {"recorded", f.recorded}, {"replayed", f.replayed},
                          {"diff", std::isfinite(f.diff) ? nlohmann::json(f.diff) : nlohmann::json("inf")},
                          {"allowed", f.allowed}};
  };
  j["first"] = first ? d(*first) : nlohmann::json(nullptr);
  j["largest"] = largest ? d(*largest) : nlohmann::json(nullptr);
  nlohmann::json fj = nlohmann::json::object();
  for (const auto& [name, s] : fields) {
    fj[name] = {{"compared", s.compared},
                {"failed", s.failed},
                {"max_diff", std::isfinite(s.max_diff) ? nlohmann::json(s.max_diff) : nlohmann::json("inf")}};
  }
  j["fields"] = fj;
  return j;
}

CompareReport run_compare(transport::Participant& participant, const SessionReader& session,
                          const rig::RigConfig* rig, const CompareOptions& options) {
  using rig::Topic;
  const auto t_start = Clock::now();
  CompareReport report;
  std::vector<std::string> inputs = options.inputs, outputs = options.outputs;
  std::string target = options.target_process;
  switch (options.controller) {
    case CompareOptions::Controller::force:
      if (inputs.empty()) inputs = {"hil/plant_state", "hil/gains"};
      if (outputs.empty()) outputs = {"hil/force_demand"};
      if (target.empty()) target = "force_controller";
      break;
    case CompareOptions::Controller::valve:
      if (inputs.empty()) inputs = {"hil/plant_state", "hil/force_demand", "hil/gains"};
      if (outputs.empty()) outputs = {"hil/valve_command"};
      if (target.empty()) target = "valve_controller";
      break;
    case CompareOptions::Controller::custom:
      if (inputs.empty() || outputs.empty()) {
        throw std::invalid_argument("compare: a custom controller needs --inputs and --outputs");
      }
      break;
  }
  report.target = target;

  // Resolve topics (an unknown one is an error naming the session's topics).
  std::vector<const TopicRecord*> in_t, out_t;
  for (const auto& n : inputs) {
    if (n == "hil/gains" || n == "gains") {
      if (const auto* g = session.find_topic(n)) in_t.push_back(g);
      continue;  // a session without gains (passive) has none to replay
    }
    in_t.push_back(&session.topic(n));
  }
  for (const auto& n : outputs) out_t.push_back(&session.topic(n));
  for (const auto* t : in_t) {
    if (t->type == nullptr) throw std::invalid_argument("compare: input " + t->name + " has an unknown type");
    report.inputs.push_back(t->name);
  }
  for (const auto* t : out_t) {
    if (t->type == nullptr) throw std::invalid_argument("compare: output " + t->name + " has an unknown type");
    report.outputs.push_back(t->name);
  }

  // Recorded inputs (in reception order), the frame each is needed by.
  struct Input {
    std::size_t writer;
    std::uint64_t need;
    std::int64_t source_ns;
    std::vector<std::uint8_t> data;
  };
  std::vector<Input> ins;
  const TopicRecord* gains_t = session.find_topic(rig::topic_name(Topic::gains));
  bool tuner_gains = false;
  {
    SessionReader::Range r;
    for (const auto* t : in_t) r.topic_ids.push_back(t->id);
    session.for_each_message(r, [&](const MessageRecord& m) {
      std::size_t w = 0;
      while (in_t[w]->id != m.topic_id) ++w;
      std::uint64_t need = m.frame_seq.value_or(0);
      if (gains_t != nullptr && m.topic_id == gains_t->id) {
        hil_idl::Gains g;
        if (decode_cdr(m.data, g) && (g.gains_seq() > 0 || g.stamp().frame_seq() > 0)) tuner_gains = true;
        need += 1;  // a set stamped j takes effect at step j + 1
      }
      ins.push_back({w, need, m.source_ns, std::vector<std::uint8_t>(m.data.begin(), m.data.end())});
      return true;
    });
  }
  const bool replay_gains = options.gains == CompareOptions::GainsMode::replay ||
                            (options.gains == CompareOptions::GainsMode::automatic && tuner_gains);
  if (!replay_gains && gains_t != nullptr) {
    std::erase_if(ins, [&](const Input& i) { return in_t[i.writer] == gains_t; });
  }
  std::stable_sort(ins.begin(), ins.end(), [](const Input& a, const Input& b) { return a.need < b.need; });

  // Recorded outputs per frame (the first sample of each frame).
  std::vector<std::map<std::uint64_t, std::vector<std::uint8_t>>> recorded(out_t.size());
  {
    SessionReader::Range r;
    for (const auto* t : out_t) r.topic_ids.push_back(t->id);
    session.for_each_message(r, [&](const MessageRecord& m) {
      if (!m.frame_seq) return true;
      std::size_t i = 0;
      while (out_t[i]->id != m.topic_id) ++i;
      recorded[i].emplace(*m.frame_seq, std::vector<std::uint8_t>(m.data.begin(), m.data.end()));
      return true;
    });
  }
  std::vector<std::uint64_t> frames;
  for (const auto& [k, v] : recorded[0]) {
    bool all = true;
    for (std::size_t i = 1; i < recorded.size(); ++i) all = all && recorded[i].count(k);
    if (all) frames.push_back(k);
  }
  if (options.max_frames > 0 && frames.size() > options.max_frames) frames.resize(options.max_frames);
  report.frames_expected = frames.size();

  // Endpoints: writers of the inputs, readers of the outputs, the target's status.
  std::vector<std::unique_ptr<ReplayWriter>> writers;
  for (const auto* t : in_t) writers.push_back(make_replay_writer(*t->type, participant, t->name, qos_of(*t, rig)));
  OutputSink sink(out_t.size());
  std::vector<std::unique_ptr<RecordingReader>> readers;
  for (std::size_t i = 0; i < out_t.size(); ++i) {
    readers.push_back(make_recording_reader(*out_t[i]->type, participant, out_t[i]->name,
                                            rig::observer_qos(qos_of(*out_t[i], rig)), sink,
                                            static_cast<std::uint16_t>(i)));
  }
  const transport::QosConfig status_qos =
      rig != nullptr ? rig::observer_qos(rig->qos_of(Topic::rig_status), 256)
                     : rig::observer_qos(rig::default_qos(Topic::rig_status, {}), 256);
  transport::Reader<hil_idl::RigStatus> status(participant, std::string(rig::topic_name(Topic::rig_status)),
                                               status_qos);
  const transport::QosConfig command_qos =
      rig != nullptr ? rig->qos_of(Topic::rig_command) : rig::default_qos(Topic::rig_command, {});
  transport::Writer<hil_idl::RigCommand> command(participant, std::string(rig::topic_name(Topic::rig_command)),
                                                 command_qos);

  auto finish = [&](const std::string& error) {
    report.error = error;
    report.pass = error.empty() && report.frames_missing == 0 && report.fields_failed == 0 &&
                  report.frames_compared == report.frames_expected && report.frames_expected > 0;
    if (report.error.empty() && report.frames_expected == 0) report.error = "the session has no output to compare";
    if (options.shutdown_target && !target.empty()) {
      hil_idl::RigCommand c;
      c.command_seq(1);
      c.kind(hil_idl::RIG_CMD_SHUTDOWN);
      c.target(target);
      c.argument("compare finished");
      command.write(c);
      (void)command.core().wait_for_acknowledgments(std::chrono::seconds(2));
    }
    report.wall_s = std::chrono::duration<double>(Clock::now() - t_start).count();
    return report;
  };

  // Wait for the controller under test to say it runs.
  {
    const auto deadline = Clock::now() + options.ready_timeout;
    bool ready = false;
    hil_idl::RigStatus s;
    while (!ready && Clock::now() < deadline) {
      if (status.wait(std::chrono::milliseconds(100))) {
        while (status.take(s)) {
          if (s.process().to_string() == target &&
              (s.state() == hil_idl::PROCESS_RUNNING || s.state() == hil_idl::PROCESS_DEGRADED)) {
            ready = true;
          }
        }
      }
    }
    if (!ready) {
      return finish("the controller under test ('" + target + "') did not report RUNNING within " +
                    std::to_string(options.ready_timeout.count()) + " ms (is it running on domain " +
                    std::to_string(participant.domain_id()) + "?)");
    }
    for (std::size_t i = 0; i < writers.size(); ++i) {
      if (!writers[i]->wait_for_matched(1, std::chrono::seconds(5))) {
        return finish("nobody reads " + in_t[i]->name + " (is the controller under test subscribed?)");
      }
    }
    for (std::size_t i = 0; i < readers.size(); ++i) {
      if (!readers[i]->wait_for_matched(1, std::chrono::seconds(5))) {
        return finish("nobody writes " + out_t[i]->name);
      }
    }
  }

  std::size_t next = 0;
  std::vector<Field> rec_fields, got_fields;
  int consecutive_missing = 0;
  for (const std::uint64_t k : frames) {
    while (next < ins.size() && ins[next].need <= k) {
      const auto& in = ins[next];
      if (writers[in.writer]->write(in.data, in.source_ns)) ++report.inputs_published;
      ++next;
    }
    if (!sink.wait(k, options.output_timeout)) {
      ++report.frames_missing;
      if (++consecutive_missing >= 3) {
        return finish("the controller stopped answering at frame " + std::to_string(k) + " (no output within " +
                      std::to_string(options.output_timeout.count()) + " ms, 3 frames in a row)");
      }
      continue;
    }
    consecutive_missing = 0;
    ++report.frames_compared;
    for (std::size_t i = 0; i < out_t.size(); ++i) {
      const auto got = sink.take(i, k);
      if (!flatten(*out_t[i]->type, recorded[i].at(k), rec_fields) || !flatten(*out_t[i]->type, got, got_fields)) {
        return finish("frame " + std::to_string(k) + " of " + out_t[i]->name + " does not decode");
      }
      compare_fields(out_t[i]->name, k, rec_fields, got_fields, options, report);
    }
  }
  return finish("");
}

}  // namespace hil::recording
