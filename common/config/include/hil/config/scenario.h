#pragma once
/// @file scenario.h
/// A scenario: everything one run needs, loaded from YAML with every key
/// checked (unknown keys, wrong types and out-of-range values are errors that
/// name the key and the file; nothing runs).
///
/// Keys follow the paper's symbols (see configs/scenarios/*.yaml and
/// docs/configuration.md): vehicle.m_s, actuator.tau, road.type, controller.mode ...

#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "hil/config/controller_config.h"
#include "hil/core/problems.h"
#include "hil/ingest/ingest.h"
#include "hil/model/plant_params.h"
#include "hil/model/actuator_faults.h"
#include "hil/model/sensor_faults.h"
#include "hil/model/sensor_model.h"
#include "hil/road/road.h"

namespace hil::config {

struct SimParams {
  double duration_s = 7.0;       ///< scenario length, > 0
  double rate_hz = 1000.0;       ///< controller / rig rate, > 0 (default 1 kHz)
  /// Whole control periods between a frame and the command it produced taking
  /// effect: 0 in lockstep and `hil sim` (ideal), 1 reproduces a real-time rig
  /// whose plant applies the newest command at its next tick.
  int command_delay_steps = 0;
  double progress_interval_s = 2.0;  ///< wall-clock seconds between progress lines (0 = none)

  double period_s() const { return 1.0 / rate_hz; }
  std::size_t step_count() const;
  Problems validate(const std::string& prefix = "sim") const;
};

struct Scenario {
  std::string name;          ///< scenario name (defaults to the file's stem)
  std::string description;
  std::string source;        ///< the file it came from (for messages and metadata)
  SimParams sim;
  model::PlantParams plant;
  model::SensorParams sensors;
  /// `faults:` (issue 17), the sensor kinds: applied by the plant side of
  /// every step (hil::sim::PlantStep), in hil sim and in the rig alike.
  std::vector<model::SensorFault> sensor_faults;
  /// `faults:` of the actuator kinds (valve, hydraulics, bypass), applied likewise.
  std::vector<model::ActuatorFault> actuator_faults;
  /// Each fault's place in the `faults:` list (sensor_fault_items[i] is
  /// sensor_faults[i]'s): its key in messages ("faults[3]") and its bit in
  /// PlantTruth::faults_active. Empty for a scenario built in code: the
  /// sensor faults first, then the actuator faults, in order.
  std::vector<std::uint32_t> sensor_fault_items;
  std::vector<std::uint32_t> actuator_fault_items;
  /// At most this many items (their bits fit a CSV column exactly).
  static constexpr std::size_t kMaxFaults = 32;

  /// The item of sensor_faults[i] / actuator_faults[i].
  std::uint32_t sensor_fault_item(std::size_t i) const noexcept;
  std::uint32_t actuator_fault_item(std::size_t i) const noexcept;
  ingest::IngestParams ingest;
  road::RoadParams road;
  ControllerConfig controller;

  /// Problems across every block (also run after overrides).
  Problems validate() const;
};

/// Loads a scenario file with `--set key=value` overrides applied on top.
/// Relative paths inside (road.file, controller.open_loop.file,
/// controller.tuner.weights) resolve against the scenario file's directory.
/// @throws ConfigError listing every problem, each with key and file.
Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides = {});

/// Parses a scenario from an already-loaded YAML tree (used by rig files,
/// which embed or reference a scenario). `where` names the source in messages,
/// `base_dir` resolves relative paths.
Scenario parse_scenario(const YAML::Node& root, const std::string& where, const std::string& base_dir);

}  // namespace hil::config
