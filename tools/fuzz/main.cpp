// hil fuzz: feed mutated copies of real inputs to the project's parsers and
// check that each is accepted or rejected with a named error (issue 20).
//
//   hil fuzz                                  every target, 10^4 inputs each
//   hil fuzz --target session --inputs 1000000 --seed 7 --json fuzz.json
//
// Exit codes: 0 no defect; 1 a defect (an undocumented exception, an error
// that does not name the file; the first ones are printed); 2 command line;
// 86 an input ran longer than --hang-limit (saved beside the work directory);
// 128 + N stopped by signal N (the results so far are printed).
// A crash ends the process: build with -DHIL_SANITIZE=address,undefined for
// the sanitizers' report.
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "hil/app/app.h"
#include "hil/fuzz/campaign.h"

namespace fs = std::filesystem;

int main(int argc, char** argv) {
  CLI::App cli("hil fuzz: seeded mutation campaigns over the scenario loader, the rig loader and the session reader");
  std::string target = "all";
  std::uint64_t inputs = 10000;
  std::uint64_t seed = 1;
  double hang_limit_s = 10.0;
  std::string work_dir;
  std::string json_out;
  std::string source_dir = HIL_SOURCE_DIR;
  std::string log_level = "info";
  cli.add_option("--target", target, "scenario | rig | session | all")->capture_default_str();
  cli.add_option("--inputs", inputs, "inputs per target")->capture_default_str()->check(CLI::PositiveNumber);
  cli.add_option("--seed", seed, "mutator seed (a failing input is reproduced by seed and index)")->capture_default_str();
  cli.add_option("--hang-limit", hang_limit_s, "one input longer than this [s] is a hang")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cli.add_option("--work-dir", work_dir, "scratch directory (default: a fresh one under the temp directory; removed)");
  cli.add_option("--source-dir", source_dir, "the source tree whose configs/ seed the corpus")->capture_default_str();
  cli.add_option("--json", json_out, "write the results as JSON");
  std::string defect_dir;
  cli.add_option("--save-defects", defect_dir, "directory for the inputs of the first defects (defect_<index>)");
  cli.add_option("--log-level", log_level, hil::app::kLogLevels)->capture_default_str();
  cli.footer("Exit codes: 0 no defect; 1 a defect; 2 command line; 86 a hang (the input is saved); 128+N signal N.");
  CLI11_PARSE(cli, argc, argv);

  try {
    hil::app::setup_logging("fuzz", log_level);
    hil::app::install_stop_handlers();
    const fs::path root = work_dir.empty() ? fs::temp_directory_path() / ("hil_fuzz_" + std::to_string(::getpid()))
                                           : fs::path(work_dir);
    hil::fuzz::Workspace ws(root, source_dir);
    std::vector<std::string> names = target == "all" ? std::vector<std::string>{"scenario", "rig", "session"}
                                                     : std::vector<std::string>{target};
    nlohmann::json j = nlohmann::json::object();
    std::uint64_t defects = 0;
    for (const auto& name : names) {
      if (hil::app::stop_requested()) break;
      const auto t = hil::fuzz::make_target(name, ws);
      hil::fuzz::CampaignOptions o;
      o.inputs = inputs;
      o.seed = seed;
      o.hang_limit_s = hang_limit_s;
      o.hang_file = root.parent_path() / ("hil_fuzz_hang_" + name + "_seed" + std::to_string(seed));
      o.defect_dir = defect_dir;
      o.stop = [] { return hil::app::stop_requested(); };
      o.progress = [&](const hil::fuzz::CampaignResult& r) {
        spdlog::info("{}: {} of {} inputs, {} accepted, {} named errors, {} defects ({:.0f} inputs/s)", name,
                     r.inputs, inputs, r.accepted, r.named_errors, r.defects,
                     static_cast<double>(r.inputs) / std::max(1e-9, r.wall_s));
      };
      spdlog::info("{}: {} corpus inputs, {} dictionary tokens, seed {}", name, t.corpus.size(), t.dictionary.size(),
                   seed);
      const auto r = hil::fuzz::run_campaign(t, o);
      defects += r.defects;
      std::cout << name << ": " << r.inputs << " inputs in " << r.wall_s << " s ("
                << static_cast<double>(r.inputs) / std::max(1e-9, r.wall_s) << " inputs/s), " << r.accepted
                << " accepted, " << r.named_errors << " named errors, " << r.defects << " defects; slowest input "
                << r.slowest_input_s << " s\n";
      for (const auto& d : r.defect_examples) std::cout << "  defect: " << d << "\n";
      std::vector<std::pair<std::uint64_t, std::string>> kinds;
      for (const auto& [k, n] : r.error_kinds) kinds.emplace_back(n, k);
      std::sort(kinds.rbegin(), kinds.rend());
      for (std::size_t i = 0; i < kinds.size() && i < 8; ++i) {
        std::cout << "  " << kinds[i].first << " × " << kinds[i].second << "\n";
      }
      j[name] = {{"inputs", r.inputs},           {"accepted", r.accepted}, {"named_errors", r.named_errors},
                 {"defects", r.defects},         {"wall_s", r.wall_s},     {"slowest_input_s", r.slowest_input_s},
                 {"defect_examples", r.defect_examples}, {"seed", seed}};
    }
    if (!json_out.empty()) std::ofstream(json_out) << j.dump(2) << "\n";
    if (defects > 0) return 1;
    return hil::app::stop_requested() ? 128 + hil::app::stop_signal() : 0;
  } catch (const std::exception& e) {
    std::cerr << "hil fuzz: error: " << e.what() << "\n";
    return 2;
  }
}
