#include "hil/sim/tuner_loading.h"

#include <filesystem>
#include <stdexcept>
#include <utility>
#include <vector>

namespace hil::sim {
namespace fs = std::filesystem;

std::string resolve_weights_path(const std::string& name_or_path) {
  if (fs::exists(name_or_path)) return name_or_path;
  const std::string file = name_or_path + ".json";
  std::vector<fs::path> roots;
#ifdef HIL_SOURCE_DIR
  roots.emplace_back(HIL_SOURCE_DIR);
#endif
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    roots.push_back(exe.parent_path() / "..");
    roots.push_back(exe.parent_path() / ".." / "..");
  }
  for (const auto& r : roots) {
    const fs::path p = r / "configs" / "tuners" / file;
    if (fs::exists(p)) return p.lexically_normal().string();
  }
  throw std::invalid_argument("controller.tuner.weights: no file '" + name_or_path +
                              "' and no configs/tuners/" + file);
}

fuzzy::TunerStage make_tuner_stage(const config::TunerConfig& config, config::ControllerMode mode) {
  fuzzy::OnlineOptions online;
  online.enabled = config.online;
  online.learning_rate = config.learning_rate;
  online.max_step = config.max_step;
  fuzzy::GainTuner t = fuzzy::GainTuner::from_file(resolve_weights_path(config.weights), online);
  const bool want_type2 = mode == config::ControllerMode::type2;
  const bool is_type2 = t.shape().type == fuzzy::FuzzyType::type2;
  if (want_type2 != is_type2) {
    throw std::invalid_argument("controller.tuner.weights: " + config.weights + " holds a " +
                                (is_type2 ? "type-2" : "type-1") + " network but controller.mode is " +
                                config::to_string(mode));
  }
  if (t.shape().n_external != fuzzy::kTunerInputCount) {
    throw std::invalid_argument("controller.tuner.weights: " + config.weights + " expects " +
                                std::to_string(t.shape().n_external) + " inputs, the tuner stage provides " +
                                std::to_string(fuzzy::kTunerInputCount));
  }
  return fuzzy::TunerStage(std::move(t), config.update_every);
}

}  // namespace hil::sim
