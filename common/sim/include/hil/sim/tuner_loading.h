#pragma once
/// @file tuner_loading.h
/// The tuner a scenario names (controller.tuner): its weights file found and
/// loaded, checked against controller.mode, as the rig stage
/// hil::fuzzy::TunerStage that `hil sim` and the tuner service run.

#include <string>

#include "hil/config/controller_config.h"
#include "hil/fuzzy/tuner_stage.h"

namespace hil::sim {

/// Resolves a tuner weights name: an existing path as given, else
/// configs/tuners/<name>.json under the source tree or beside the binary.
/// @throws std::invalid_argument naming the key and the name
std::string resolve_weights_path(const std::string& name_or_path);

/// Loads the weights named in `config` (a path, or a name under configs/tuners/).
/// @throws std::invalid_argument naming the file on any problem (a type-1
///         network for controller.mode type2, or the reverse, included)
fuzzy::TunerStage make_tuner_stage(const config::TunerConfig& config, config::ControllerMode mode);

}  // namespace hil::sim
