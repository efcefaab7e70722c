#pragma once
/// @file simulator.h
/// The monolithic simulator (`hil sim`): every rig component in one process,
/// no DDS. The golden reference for lockstep rig runs and the fast path for
/// sweeps and training.
///
/// Step k (t_k = k / rate):
///   truth_k  = plant state at t_k             frame_k = sensors(truth_k)
///   state_k  = ingest(frame_k)                out_k   = control stack(state_k)
///   plant.advance(i_sv applied, 1/rate)       row_k   = (truth_k, state_k, out_k)
/// with the plant side a PlantStep (plant_step.h), the plant service's own step.
/// The applied command is out_{k−d} for sim.command_delay_steps = d (0 = ideal).
///
/// A run ends early, with what it has (rows 0..steps-1 handed to the sink,
/// metrics over them), in two cases, both reported in SimResult::outcome:
///  - diverged: the plant state after an advance is not finite (a stiff or
///    unstable parameter set, explicit RK4 beyond its stability limit). The
///    run stops at the first such state; SimResult::error names the step,
///    the time and the state component ("plant state diverged at step 12
///    (t = 0.012 s): z_u_m = nan"). Rows are finite up to there.
///  - interrupted: `stop` (checked before every control step) returned true.

#include <chrono>
#include <deque>
#include <functional>
#include <memory>
#include <string>

#include "hil/config/scenario.h"
#include "hil/ingest/ingest.h"
#include "hil/metrics/ride_metrics.h"
#include "hil/model/quarter_car_plant.h"
#include "hil/model/sensor_model.h"
#include "hil/road/road.h"
#include "hil/sim/control_stack.h"
#include "hil/sim/plant_step.h"
#include "hil/run/run_row.h"

namespace hil::sim {

/// Builds the metrics accumulator a scenario's run reports with.
metrics::MetricsParams metrics_params_for(const config::Scenario& scenario);

/// Adds one row to a metrics accumulator (shared by sim, rig and bag export).
void add_row(metrics::RideMetrics& metrics, const run::RunRow& row, double static_tyre_load_n);

enum class SimOutcome : std::uint8_t { completed, interrupted, diverged };
const char* to_string(SimOutcome o) noexcept;

struct SimResult {
  SimOutcome outcome = SimOutcome::completed;
  std::string error;            ///< diverged: the step, time and state component
  std::size_t steps = 0;        ///< rows handed on (the scenario's step count when completed)
  std::size_t steps_expected = 0;
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;
  metrics::RideSummary metrics;
  std::uint64_t rejected_frames = 0;
  std::uint64_t rejected_gains = 0;
  /// Simulated seconds per wall-clock second.
  double real_time_factor() const { return wall_time_s > 0 ? sim_time_s / wall_time_s : 0.0; }
};

class Simulator {
 public:
  using RowSink = std::function<void(const run::RunRow&)>;
  using Progress = std::function<void(double sim_t_s, double fraction)>;
  /// Polled before every control step (e.g. hil::app::stop_requested); true ends the run.
  using StopCheck = bool (*)();

  /// @throws ConfigError / std::invalid_argument on an invalid scenario.
  explicit Simulator(const config::Scenario& scenario);

  /// Runs the whole scenario, calling `sink` per row (may be empty), until
  /// it completes, diverges or `stop` returns true (see the file comment).
  SimResult run(const RowSink& sink = {}, const Progress& progress = {}, StopCheck stop = nullptr);

  const config::Scenario& scenario() const { return scenario_; }

 private:
  config::Scenario scenario_;
  PlantStep plant_;  ///< road, plant, sensors and safe state: the plant service's step
  ingest::Ingest ingest_;
  ControlStack stack_;
};

}  // namespace hil::sim
