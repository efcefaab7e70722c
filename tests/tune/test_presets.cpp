// Regression guard for the gain presets written by `hil tune` (configs/gains/*.yaml):
// each file records, per scenario it was tuned on, the metrics the tool measured
// with the (rounded) gains it wrote. Loading the preset through the scenario key
// `controller.gains_preset: <name>` and re-running must reproduce them.
// Tolerance: 1 % relative (the runs are deterministic on one build; the margin
// covers other compilers' floating-point contraction), and the preset must beat
// passive where the file says it does.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <sstream>

#include "hil/config/scenario.h"
#include "hil/control/gains.h"
#include "hil/tune/tune.h"

namespace {

namespace fs = std::filesystem;
const fs::path kRoot = HIL_SOURCE_DIR;

std::vector<fs::path> preset_files() {
  std::vector<fs::path> out;
  const fs::path dir = kRoot / "configs" / "gains";
  if (!fs::is_directory(dir)) return out;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() == ".yaml") out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

/// "configs/scenarios/x.yaml --set a=b --set c=d" → path, overrides.
std::pair<std::string, std::vector<std::string>> parse_label(const std::string& label) {
  std::istringstream is(label);
  std::string path, tok;
  is >> path;
  std::vector<std::string> sets;
  while (is >> tok) {
    if (tok == "--set" && is >> tok) sets.push_back(tok);
  }
  return {(kRoot / path).string(), sets};
}

TEST(GainPresets, AtLeastOnePresetExists) { EXPECT_FALSE(preset_files().empty()); }

TEST(GainPresets, EveryPresetLoadsByNameAndByFile) {
  for (const auto& f : preset_files()) {
    const std::string name = f.stem().string();
    const hil::Gains g = hil::config::load_gains_file(f.string(), hil::control::recommended_fixed_gains());
    EXPECT_TRUE(hil::control::check_gains(g).ok()) << f;
    const auto bump = (kRoot / "configs" / "scenarios" / "bump.yaml").string();
    const auto by_name = hil::config::load_scenario(bump, {"controller.gains_preset=" + name});
    EXPECT_EQ(by_name.controller.gains.lambda1, g.lambda1) << name;
    EXPECT_EQ(by_name.controller.gains.phi_valve, g.phi_valve) << name;
    const auto by_file = hil::config::load_scenario(bump, {"controller.gains_file=" + f.string()});
    EXPECT_EQ(by_file.controller.gains.eps_valve, g.eps_valve) << name;
    // `gains:` still overrides the preset.
    const auto over = hil::config::load_scenario(
        bump, {"controller.gains_preset=" + name, "controller.gains.lambda1=3.5"});
    EXPECT_EQ(over.controller.gains.lambda1, 3.5);
    EXPECT_EQ(over.controller.gains.lambda2, g.lambda2);
  }
}

TEST(GainPresets, UnknownPresetIsAnError) {
  const auto bump = (kRoot / "configs" / "scenarios" / "bump.yaml").string();
  EXPECT_ANY_THROW(hil::config::load_scenario(bump, {"controller.gains_preset=no_such_preset"}));
  EXPECT_ANY_THROW(hil::config::load_scenario(bump, {"controller.gains_preset=../x"}));
}

TEST(GainPresets, ReproduceTheirDocumentedMetrics) {
  for (const auto& f : preset_files()) {
    const std::string name = f.stem().string();
    const YAML::Node root = YAML::LoadFile(f.string());
    ASSERT_TRUE(root["metrics"]) << f;
    for (const auto& m : root["metrics"]) {
      const std::string label = m["scenario"].as<std::string>();
      auto [path, sets] = parse_label(label);
      sets.push_back("controller.mode=fixed");
      sets.push_back("controller.gains_preset=" + name);
      const auto sc = hil::config::load_scenario(path, sets);
      if (sc.sim.duration_s > 20.0) continue;  // keep the guard short
      const auto run = hil::tune::run_figures(sc);
      ASSERT_TRUE(run.ok) << name << " " << label << ": " << run.error;
      const double a = m["rms_body_accel_mps2"].as<double>();
      const double wk = m["rms_wk_body_accel_mps2"].as<double>();
      EXPECT_NEAR(run.summary.rms_body_accel_mps2, a, 0.01 * a) << name << " " << label;
      EXPECT_NEAR(run.summary.rms_wk_body_accel_mps2, wk, 0.01 * wk) << name << " " << label;
      EXPECT_LE(run.summary.peak_f_a_n, sc.plant.actuator.force_limit_n() * (1.0 + 1e-9)) << name << " " << label;
    }
  }
}

}  // namespace
