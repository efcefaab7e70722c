#include "hil/recording/run_join.h"

#include <map>
#include <vector>

#include <nlohmann/json.hpp>

#include "hil/control/gains.h"
#include "hil/recording/cdr.h"
#include "hil/rig/inputs.h"
#include "hil/rig/topics.h"
#include "hil/transport/convert.h"

namespace hil::recording {

namespace {

constexpr std::uint8_t kTruth = 1, kState = 2, kDemand = 4, kCommand = 8, kAll = 15;

struct Partial {
  std::uint8_t have = 0;
  PlantTruth truth;
  PlantState state;
  ForceDemand demand;
  ValveCommand command;
};

bool parse_gains(const std::string& text, Gains& g) {
  const auto j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return false;
  auto get = [&](const char* k, double& v) {
    if (j.contains(k) && j[k].is_number()) v = j[k].get<double>();
  };
  get("lambda1", g.lambda1);
  get("lambda2", g.lambda2);
  get("lambda3", g.lambda3);
  get("lambda4", g.lambda4);
  get("lambda5", g.lambda5);
  get("eps_force", g.eps_force);
  get("phi_force", g.phi_force);
  get("eps_valve", g.eps_valve);
  get("phi_valve", g.phi_valve);
  return true;
}

}  // namespace

JoinParams join_params(const SessionReader& session) {
  JoinParams p;
  const auto cascade = session.metadata("controller_cascade");
  const auto tuned = session.metadata("controller_tuned");
  const auto initial = session.metadata("initial_gains");
  std::optional<Gains> first_set;
  bool any_beyond_zero = false;
  if (const auto* t = session.find_topic(rig::topic_name(rig::Topic::gains))) {
    session.for_each_message({{t->id}, std::nullopt, std::nullopt}, [&](const MessageRecord& m) {
      hil_idl::Gains g;
      if (!decode_cdr(m.data, g)) return true;
      if (!first_set) first_set = transport::from_idl(g);
      if (g.stamp().frame_seq() > 0) any_beyond_zero = true;
      return true;
    });
  }
  p.cascade = cascade ? *cascade == "1" : first_set.has_value();
  p.tuned = tuned ? *tuned == "1" : any_beyond_zero;
  if (!(initial && parse_gains(*initial, p.initial)) && first_set) p.initial = *first_set;
  if (const auto pp = session.metadata("plant_process")) p.plant_process = *pp;
  if (const auto n = session.metadata("step_count")) p.expected_rows = std::stoull(*n);
  return p;
}

JoinCounts join_run(const SessionReader& session, const JoinParams& params,
                    const std::function<void(const run::RunRow&)>& sink) {
  using rig::Topic;
  JoinCounts counts;
  const auto& truth_t = session.topic(rig::topic_name(Topic::plant_truth));
  const auto& state_t = session.topic(rig::topic_name(Topic::plant_state));
  const auto& demand_t = session.topic(rig::topic_name(Topic::force_demand));
  const auto& command_t = session.topic(rig::topic_name(Topic::valve_command));
  const auto* gains_t = session.find_topic(rig::topic_name(Topic::gains));
  const auto* status_t = session.find_topic(rig::topic_name(Topic::rig_status));

  std::map<std::uint64_t, Partial> frames;
  std::vector<Gains> gains;
  std::map<std::uint64_t, bool> safe_changes;
  bool plant_safe = false;

  SessionReader::Range range;
  range.topic_ids = {truth_t.id, state_t.id, demand_t.id, command_t.id};
  if (gains_t != nullptr) range.topic_ids.push_back(gains_t->id);
  if (status_t != nullptr) range.topic_ids.push_back(status_t->id);

  auto put = [&](std::uint64_t k, std::uint8_t bit, auto&& assign) {
    Partial& p = frames[k];
    if ((p.have & bit) != 0) {
      ++counts.duplicates;
      return;
    }
    assign(p);
    p.have = static_cast<std::uint8_t>(p.have | bit);
  };

  auto bad = [&](const MessageRecord& m) {
    const TopicRecord* t = session.find_topic(m.topic_id);
    counts.undecodable.add(t != nullptr ? t->name : "topic id " + std::to_string(m.topic_id), m.id);
  };
  session.for_each_message(range, [&](const MessageRecord& m) {
    if (m.topic_id == truth_t.id) {
      hil_idl::PlantTruth s;
      if (!decode_cdr(m.data, s)) return bad(m), true;
      const PlantTruth v = transport::from_idl(s);
      put(v.stamp.frame_seq, kTruth, [&](Partial& p) { p.truth = v; });
    } else if (m.topic_id == state_t.id) {
      hil_idl::PlantState s;
      if (!decode_cdr(m.data, s)) return bad(m), true;
      const PlantState v = transport::from_idl(s);
      put(v.stamp.frame_seq, kState, [&](Partial& p) { p.state = v; });
    } else if (m.topic_id == demand_t.id) {
      hil_idl::ForceDemand s;
      if (!decode_cdr(m.data, s)) return bad(m), true;
      const ForceDemand v = transport::from_idl(s);
      put(v.stamp.frame_seq, kDemand, [&](Partial& p) { p.demand = v; });
    } else if (m.topic_id == command_t.id) {
      hil_idl::ValveCommand s;
      if (!decode_cdr(m.data, s)) return bad(m), true;
      const ValveCommand v = transport::from_idl(s);
      put(v.stamp.frame_seq, kCommand, [&](Partial& p) { p.command = v; });
    } else if (gains_t != nullptr && m.topic_id == gains_t->id) {
      hil_idl::Gains s;
      if (!decode_cdr(m.data, s)) return bad(m), true;
      gains.push_back(transport::from_idl(s));
      ++counts.gains_sets;
    } else if (status_t != nullptr && m.topic_id == status_t->id) {
      hil_idl::RigStatus s;
      if (!decode_cdr(m.data, s)) return bad(m), true;
      if (s.process().to_string() != params.plant_process) return true;
      const bool safe = s.state() == hil_idl::PROCESS_SAFE_STATE;
      if (safe != plant_safe && s.state() != hil_idl::PROCESS_STARTING) {
        safe_changes[s.stamp().frame_seq()] = safe;
        plant_safe = safe;
      }
    }
    return true;
  });

  std::uint64_t expected = params.expected_rows;
  if (expected == 0 && !frames.empty()) expected = frames.rbegin()->first + 1;

  std::optional<control::GainGuard> guard;
  std::optional<rig::GainsInbox> inbox;
  if (params.cascade) {
    guard.emplace(params.initial);
    inbox.emplace(*guard, gains.size() + 1);
    for (const auto& g : gains) inbox->push(g);
  }
  for (std::uint64_t k = 0; k < expected; ++k) {
    const auto it = frames.find(k);
    const bool have_gains = !params.cascade || !params.tuned || k == 0 || inbox->have_through(k - 1);
    if (it == frames.end() || it->second.have != kAll || !have_gains) {
      ++counts.incomplete;
      if (inbox) inbox->apply_before(k);
      continue;
    }
    Gains g{};
    if (inbox) {
      inbox->apply_before(k);
      g = guard->gains();
    } else {
      g = Gains{};
    }
    const Partial& p = it->second;
    run::RunRow row = run::make_row(p.truth, p.state, p.demand, p.command, params.cascade ? g : Gains{});
    const auto sc = safe_changes.upper_bound(k);
    row.safe_state = (sc != safe_changes.begin() && std::prev(sc)->second) ? 1.0 : 0.0;
    ++counts.rows;
    sink(row);
  }
  return counts;
}

}  // namespace hil::recording
