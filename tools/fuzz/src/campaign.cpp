#include "hil/fuzz/campaign.h"

#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <typeinfo>

#include "hil/config/scenario.h"
#include "hil/core/problems.h"
#include "hil/fuzz/mutator.h"
#include "hil/recording/cdr.h"
#include "hil/recording/session.h"
#include "hil/recording/types.h"
#include "hil/rig/rig_config.h"
#include "hil/transport/types.h"

namespace hil::fuzz {

namespace fs = std::filesystem;

namespace {

std::string read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_all(const fs::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error(p.string() + ": cannot write the fuzz input");
}

std::vector<std::string> files_in(const fs::path& dir, const std::string& ext) {
  std::vector<fs::path> paths;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.is_regular_file() && e.path().extension() == ext) paths.push_back(e.path());
  }
  std::sort(paths.begin(), paths.end());
  std::vector<std::string> out;
  for (const auto& p : paths) out.push_back(read_all(p));
  return out;
}

/// A documented error names the input: otherwise it is a defect too.
Outcome named_or_defect(const std::string& message, const std::string& path) {
  if (message.find(path) != std::string::npos) return {Outcome::Kind::named_error, message};
  return {Outcome::Kind::defect, "error without the file's name: " + message};
}

template <class F>
Outcome guarded(const std::string& path, F&& parse) {
  try {
    parse();
    return {};
  } catch (const ConfigError& e) {
    return named_or_defect(e.what(), path);
  } catch (const recording::SessionError& e) {
    return named_or_defect(e.what(), path);
  } catch (const std::exception& e) {
    return {Outcome::Kind::defect, std::string("undocumented exception ") + typeid(e).name() + ": " + e.what()};
  } catch (...) {
    return {Outcome::Kind::defect, "a non-std exception"};
  }
}

/// The first words of a message after the file's name: its kind.
std::string kind_of(const std::string& message, const std::string& path) {
  std::string m = message;
  const auto at = m.find(path);
  if (at != std::string::npos) m = m.substr(at + path.size());
  const auto colon = m.find(": ", m.find(" = ") == std::string::npos ? 0 : m.find(" = "));
  if (colon != std::string::npos) m = m.substr(colon + 2);
  std::istringstream words(m);
  std::string w, out;
  for (int k = 0; k < 4 && words >> w; ++k) out += (out.empty() ? "" : " ") + w;
  return out.substr(0, 60);
}

}  // namespace

Workspace::Workspace(const fs::path& root, const fs::path& source_dir) : root_(root), source_dir_(source_dir) {
  fs::remove_all(root_);
  fs::create_directories(root_);
  for (const char* d : {"gains", "tuners", "scenarios"}) {
    fs::create_directory_symlink(source_dir_ / "configs" / d, root_ / d);
  }
  for (const char* d : {"fuzz_scenarios", "rigs", "session"}) fs::create_directories(root_ / d);
}

Workspace::~Workspace() {
  std::error_code ec;
  fs::remove_all(root_, ec);
}

Target scenario_target(const Workspace& w) {
  Target t;
  t.name = "scenario";
  t.corpus = files_in(w.source_dir() / "configs" / "scenarios", ".yaml");
  t.dictionary = Mutator::yaml_dictionary();
  for (auto& k : Mutator::keys_of(t.corpus)) t.dictionary.push_back(k);
  const std::string path = (w.root() / "fuzz_scenarios" / "input.yaml").string();
  t.run = [path](const std::string& input) {
    write_all(path, input);
    return guarded(path, [&] { (void)config::load_scenario(path); });
  };
  return t;
}

Target rig_target(const Workspace& w) {
  Target t;
  t.name = "rig";
  t.corpus = files_in(w.source_dir() / "configs" / "rigs", ".yaml");
  // The deploy layouts' scenarios are two levels up: the same file one level up here.
  for (auto text : files_in(w.source_dir() / "deploy" / "rigs", ".yaml")) {
    const std::string from = "../../configs/scenarios/";
    for (auto at = text.find(from); at != std::string::npos; at = text.find(from)) {
      text.replace(at, from.size(), "../scenarios/");
    }
    t.corpus.push_back(std::move(text));
  }
  t.dictionary = Mutator::yaml_dictionary();
  for (auto& k : Mutator::keys_of(t.corpus)) t.dictionary.push_back(k);
  const std::string path = (w.root() / "rigs" / "input.yaml").string();
  t.run = [path](const std::string& input) {
    write_all(path, input);
    return guarded(path, [&] { (void)rig::load_rig(path); });
  };
  return t;
}

namespace {

/// A finalized session with three topics, messages, a loss and events.
std::string sample_session(const fs::path& path, bool finalize) {
  using namespace recording;
  {
    SessionWriter w(path.string(), {});
    w.set_metadata("rig_name", "fuzz");
    w.set_metadata("step_count", "4");
    const auto* ps = find_type("hil_idl::PlantState");
    const auto* vc = find_type("hil_idl::ValveCommand");
    const auto* st = find_type("hil_idl::RigStatus");
    const auto t1 = w.add_topic("hil/plant_state", std::string(ps->type_name), std::string(ps->resolved_idl()),
                                qos_to_json({}));
    const auto t2 = w.add_topic("hil/valve_command", std::string(vc->type_name), std::string(vc->resolved_idl()),
                                qos_to_json({}));
    const auto t3 = w.add_topic("hil/rig_status", std::string(st->type_name), std::string(st->resolved_idl()),
                                qos_to_json({}));
    const auto w1 = w.add_writer(t1, "00112233445566778899aabbccddeeff", 1);
    const auto w2 = w.add_writer(t2, "ffeeddccbbaa99887766554433221100", 1);
    const auto w3 = w.add_writer(t3, "0123456789abcdef0123456789abcdef", 1);
    w.begin();
    for (std::uint64_t k = 0; k < 4; ++k) {
      hil_idl::PlantState s;
      s.stamp().frame_seq(k);
      s.z_s_m(0.01 * static_cast<double>(k));
      w.add_message(t1, w1, 10 + static_cast<std::int64_t>(k), 20 + static_cast<std::int64_t>(k), k + 1, k, encode_cdr(s));
      hil_idl::ValveCommand c;
      c.stamp().frame_seq(k);
      c.i_sv_m(1e-4 * static_cast<double>(k));
      w.add_message(t2, w2, 30 + static_cast<std::int64_t>(k), 40 + static_cast<std::int64_t>(k), k + 1, k, encode_cdr(c));
    }
    hil_idl::RigStatus r;
    r.process("plant");
    r.detail("running");
    w.add_message(t3, w3, 50, 60, 1, 0, encode_cdr(r));
    w.add_loss(t1, "sequence_gap", w1, 6, 2, 70);
    w.add_event(1, "start", "fuzz");
    w.commit();
    if (finalize) w.finalize();
  }
  return read_all(path);
}

}  // namespace

Target session_target(const Workspace& w) {
  Target t;
  t.name = "session";
  t.corpus.push_back(sample_session(w.root() / "session" / "corpus.db3", true));
  // Binary format: the edge values of the mutator plus SQLite's own words.
  t.dictionary = {"SQLite format 3", std::string("\x00\x00\x10\x00", 4), std::string("\xff\xff\xff\xff", 4),
                  "CREATE TABLE", "messages", "topics", "hil_idl::PlantState"};
  const std::string path = (w.root() / "session" / "input.db3").string();
  t.run = [path](const std::string& input) {
    for (const char* suffix : {"-wal", "-shm", "-journal"}) {
      std::error_code ec;
      fs::remove(path + suffix, ec);
    }
    write_all(path, input);
    return guarded(path, [&] {
      recording::SessionReader r(path);
      (void)r.summaries();
      (void)r.losses();
      (void)r.events();
      std::vector<recording::Field> fields;
      r.for_each_message({}, [&](const recording::MessageRecord& m) {
        const auto* topic = r.find_topic(m.topic_id);
        if (topic != nullptr && topic->type != nullptr) (void)recording::flatten(*topic->type, m.data, fields);
        return true;
      });
      (void)r.integrity_check();
    });
  };
  return t;
}

Target make_target(const std::string& name, const Workspace& w) {
  if (name == "scenario") return scenario_target(w);
  if (name == "rig") return rig_target(w);
  if (name == "session") return session_target(w);
  throw std::invalid_argument("unknown fuzz target '" + name + "' (scenario, rig, session)");
}

CampaignResult run_campaign(const Target& target, const CampaignOptions& options) {
  if (target.corpus.empty()) throw std::invalid_argument(target.name + ": empty corpus");
  CampaignResult result;
  Mutator mutator(options.seed, target.dictionary);
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();

  // The hang guard: an input still running after the limit is saved, then
  // the process ends (a parser stuck in a loop cannot be interrupted).
  std::atomic<std::int64_t> started_ns{0};
  std::atomic<bool> done{false};
  std::string current;
  std::atomic<std::uint64_t> current_index{0};
  std::thread guard([&] {
    while (!done.load()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      const std::int64_t s = started_ns.load();
      if (s == 0) continue;
      const double running_s = static_cast<double>(Clock::now().time_since_epoch().count() - s) * 1e-9;
      if (running_s > options.hang_limit_s) {
        if (!options.hang_file.empty()) write_all(options.hang_file, current);
        std::fprintf(stderr, "hil fuzz: %s: input %llu (seed %llu) still running after %.1f s: a hang%s%s\n",
                     target.name.c_str(), static_cast<unsigned long long>(current_index.load()),
                     static_cast<unsigned long long>(options.seed), running_s,
                     options.hang_file.empty() ? "" : "; saved to ", options.hang_file.string().c_str());
        std::fflush(stderr);
        std::_Exit(kHangExitCode);
      }
    }
  });

  const std::uint64_t every = std::max<std::uint64_t>(1, options.inputs / 10);
  for (std::uint64_t i = 0; i < options.inputs; ++i) {
    if (options.stop && options.stop()) break;
    const std::string& base = target.corpus[i % target.corpus.size()];
    const std::string& other = target.corpus[(i / target.corpus.size() + 1) % target.corpus.size()];
    // Every 16th input unmutated corpus: the accepted path stays exercised.
    std::string input = i % 16 == 0 ? base : mutator.mutate(base, other);
    current_index.store(i);
    current = input;  // (only read by the guard once this input is stuck)
    const auto a = Clock::now();
    started_ns.store(a.time_since_epoch().count());
    const Outcome o = target.run(input);
    started_ns.store(0);
    result.slowest_input_s = std::max(result.slowest_input_s, std::chrono::duration<double>(Clock::now() - a).count());
    ++result.inputs;
    switch (o.kind) {
      case Outcome::Kind::accepted: ++result.accepted; break;
      case Outcome::Kind::named_error: {
        ++result.named_errors;
        const std::string k = kind_of(o.text, "input.");
        if (result.error_kinds.size() < 40 || result.error_kinds.count(k) > 0) ++result.error_kinds[k];
        break;
      }
      case Outcome::Kind::defect:
        ++result.defects;
        if (result.defect_examples.size() < 5) {
          result.defect_examples.push_back("input " + std::to_string(i) + ": " + o.text.substr(0, 400));
          if (!options.defect_dir.empty()) write_all(options.defect_dir / ("defect_" + std::to_string(i)), input);
        }
        break;
    }
    if (options.progress && (i + 1) % every == 0) {
      result.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
      options.progress(result);
    }
  }
  done.store(true);
  guard.join();
  result.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  return result;
}

}  // namespace hil::fuzz
