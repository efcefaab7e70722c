#pragma once
/// @file controller_config.h
/// The `controller:` block of a scenario: which mode drives the valve and
/// with what gains and loop parameters.

#include <string>

#include "hil/control/control_params.h"
#include "hil/core/problems.h"
#include "hil/core/signals.h"

namespace hil::config {

enum class ControllerMode : std::uint8_t {
  passive,    ///< f_a ≡ 0: the actuator is disabled
  open_loop,  ///< i_sv(t) from a CSV table (checks the actuator model on its own)
  fixed,      ///< cascade DSMC with fixed gains
  type1,      ///< cascade DSMC, gains from the type-1 fuzzy neural tuner
  type2,      ///< cascade DSMC, gains from the interval type-2 fuzzy neural tuner
};

const char* to_string(ControllerMode mode);

/// The controller's model relative to the plant: its value = plant value × factor.
/// Robustness rows set e.g. m_s: 1.2 (model 20 % heavier than the plant).
struct ModelErrorFactors {
  double m_s = 1.0;
  double k_s = 1.0;
  double tau = 1.0;
  Problems validate(const std::string& prefix) const;
};

struct OpenLoopConfig {
  std::string file;  ///< CSV `t,i_sv` (spool metres), linear interpolation, held at the ends
};

struct TunerConfig {
  std::string weights;         ///< weights file (JSON) or a name under configs/tuners/
  bool online = false;         ///< online gradient descent during the run
  double learning_rate = 1e-3; ///< online step size
  double max_step = 1e-2;      ///< largest change of any parameter per update
  int update_every = 1;        ///< tuner runs every N control steps (>= 1)
};

struct ControllerConfig {
  ControllerMode mode = ControllerMode::passive;
  /// paper | recommended (built in, gains.h) | any other name: the gains file
  /// `<scenario dir>/../gains/<name>.yaml`, else `configs/gains/<name>.yaml`
  /// (from the working directory), e.g. `best_iso` written by `hil tune`.
  /// Order of application: preset, then `gains_file:`, then `gains:` overrides.
  std::string gains_preset = "recommended";
  /// Optional gains file (YAML, see load_gains_file), relative to the scenario's
  /// directory; applied over the preset. Empty = none.
  std::string gains_file;
  Gains gains;                               ///< initial (tuned modes) or fixed gains
  control::ControlParams control;            ///< loop parameters; model copies from the plant × model_error
  ModelErrorFactors model_error;
  OpenLoopConfig open_loop;
  TunerConfig tuner;

  bool uses_cascade() const {
    return mode == ControllerMode::fixed || mode == ControllerMode::type1 || mode == ControllerMode::type2;
  }
  bool uses_tuner() const { return mode == ControllerMode::type1 || mode == ControllerMode::type2; }
};

/// Reads a gains file: a YAML map with a `gains:` block of any of lambda1..lambda5,
/// eps_force, phi_force, eps_valve, phi_valve (missing fields keep `base`), plus
/// the descriptive keys `name`, `description`, `tuned_on`, `command`, `metrics`
/// (free-form, ignored here). Any other key is an error.
/// @throws ConfigError naming the file and every problem.
Gains load_gains_file(const std::string& path, const Gains& base);

/// The file a non-built-in preset name refers to (see ControllerConfig::gains_preset),
/// or "" if none exists. Names are [A-Za-z0-9_-]+.
std::string find_gains_preset(const std::string& name, const std::string& scenario_dir);

}  // namespace hil::config
