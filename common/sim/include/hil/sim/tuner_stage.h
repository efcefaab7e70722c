#pragma once
/// @file tuner_stage.h
/// The fuzzy gain tuner as a rig stage: picks its inputs from the loop's
/// signals, runs the recurrent IT2 (or type-1) network, and proposes the
/// gains for the next step. Shared by `hil sim` and the tuner service.
///
/// Inputs (documented in docs/model.md, "Tuner"), normalised by the weights
/// file's scales:
///   u1 = s            force-loop surface: how far the body is from the sliding motion
///   u2 = f_a − f_d    valve-loop force error [N]: how well the actuator follows
///   u3 = z̈_s          body acceleration [m/s²]: the comfort the gains are for
/// plus the network's own previous outputs (the recurrent inputs).

#include <memory>

#include "hil/config/controller_config.h"
#include "hil/core/signals.h"
#include "hil/fuzzy/tuner.h"

namespace hil::sim {

inline constexpr int kTunerInputCount = 3;

/// The tuner's inputs for one step.
void tuner_inputs(const PlantState& state, const ForceDemand& demand, double out[kTunerInputCount]);

class TunerStage {
 public:
  /// Loads the weights named in `config` (a path, or a name under configs/tuners/).
  /// @throws std::invalid_argument naming the file on any problem.
  TunerStage(const config::TunerConfig& config, config::ControllerMode mode);

  /// Proposes gains from step k's signals. Real-time safe.
  Gains update(const PlantState& state, const ForceDemand& demand, const ValveCommand& command);
  void reset();
  const fuzzy::GainTuner& tuner() const { return tuner_; }

 private:
  fuzzy::GainTuner tuner_;
  int update_every_;
  std::uint64_t steps_ = 0;
  Gains last_;
};

/// Resolves a tuner weights name: an existing path as given, else
/// configs/tuners/<name>.json under the source tree or beside the binary.
std::string resolve_weights_path(const std::string& name_or_path);

}  // namespace hil::sim
