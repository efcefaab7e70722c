#pragma once
/// @file train.h
/// `hil train`: the paper's two training stages for the gain tuner (section 4).
///
/// Offline (train_all):
///   1. conditions: varied roads (bump, sine, ISO 8608 B-D at several speeds,
///      filtered steps) on nominal and deliberately perturbed plants (m_s, k_s,
///      τ of the plant changed while the controller keeps the nominal model);
///   2. per condition a coordinate search in log λ1..λ3 for the fixed gains
///      minimising cost() (λ4, λ5, ε, φ stay at the recommended set);
///   3. the trajectory run with those gains gives the tuner inputs
///      u = (s, f_a − f_d, z̈_s) every `sample_every` steps; the targets are the
///      condition's gains mapped to network outputs (gain_to_output);
///   4. type-2 and type-1 networks trained by Adam (train_offline) on that set.
/// Everything is single-threaded per run and seeded: the same options give
/// bit-identical weights files.
///
/// Online: see hil/fuzzy/tuner_stage.h (controller.tuner.online).

#include <Eigen/Core>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "hil/config/scenario.h"
#include "hil/core/signals.h"
#include "hil/fuzzy/tuner.h"
#include "hil/metrics/ride_metrics.h"
#include "hil/run/run_row.h"

namespace hil::train {

/// One road + plant condition. Plant factors multiply the nominal plant; the
/// controller's model stays nominal (model_error = 1 / factor).
struct Condition {
  std::string name;
  std::string road_type;  ///< bump | sine | step | iso8608 | paper1
  double duration_s = 4.0;
  double height_m = 0.05;     ///< bump / step height
  double length_s = 0.5;      ///< bump length
  double start_s = 0.5;       ///< bump / step / sine start
  double amplitude_m = 0.02;  ///< sine
  double frequency_hz = 1.5;  ///< sine
  std::string iso_class = "C";
  double speed_kmh = 72.0;
  std::uint64_t seed = 1;
  bool filter = true;  ///< tyre-enveloping road filter
  double m_s = 1.0, k_s = 1.0, tau = 1.0;
};

/// The training conditions (documented in docs/tuner-results.md).
std::vector<Condition> training_conditions();
/// Evaluation cases: the documented scenarios plus held-out ones (held_out = true).
struct EvalCase {
  Condition condition;
  bool held_out = false;
};
std::vector<EvalCase> evaluation_cases();

/// Controller choice for a run.
struct Controller {
  config::ControllerMode mode = config::ControllerMode::fixed;
  std::string preset = "recommended";  ///< fixed: paper | recommended
  bool custom_gains = false;
  Gains gains;                 ///< with custom_gains: λ1..λ5 overrides
  std::string weights;         ///< type1 / type2: weights path
  bool online = false;
  double learning_rate = 1e-3;
  double max_step = 1e-2;
};

config::Scenario make_scenario(const Condition& c, const Controller& ctl);

/// Ride figures of one run (own RMS of displacement and velocity, which the
/// RideSummary does not carry) and the documented cost.
struct RunFigures {
  double rms_z_s = 0.0, rms_dz_s = 0.0, rms_ddz_s = 0.0, rms_wk = 0.0;
  double max_travel = 0.0, limit_fraction = 0.0, cost = 0.0;
  std::uint64_t rejected_gains = 0;
};

/// J = rms_wk + 20·rms(z_s) + 50·max(0, max_travel − 0.08 m) + 2·(time at force limit / duration)
double cost(const metrics::RideSummary& m, double rms_z_s);

using RowCallback = std::function<void(const run::RunRow&)>;
RunFigures run(const config::Scenario& sc, const RowCallback& rows = {});

struct SearchResult {
  Gains gains;
  double cost = 0.0;
  double start_cost = 0.0;
  int evaluations = 0;
};
/// Coordinate search in log λ1..λ3 from the recommended set: factors 2, √2, 2^¼;
/// a coordinate keeps moving while the cost falls; bounds are the tuner's gain ranges.
SearchResult search_gains(const Condition& c, const fuzzy::GainRanges& ranges, int levels = 3);

/// The tuner's gain ranges and base gains (recommended set) used for training.
fuzzy::GainRanges tuner_ranges();
Gains tuner_base_gains();

/// Teacher-forced dataset, raw (un-normalised) inputs: for each condition, the
/// trajectory with its gains, inputs every sample_every steps. Recurrent slots
/// hold the condition's target plus seeded Gaussian noise of `recurrent_noise`
/// (network output units) so the network cannot learn the identity on its fed-back outputs.
fuzzy::Dataset build_dataset(const std::vector<Condition>& conds, const std::vector<Gains>& targets,
                             const fuzzy::GainRanges& ranges, int sample_every, double recurrent_noise,
                             std::uint64_t seed);

struct NetOptions {
  std::size_t rules = 9;
  std::size_t epochs = 150;
  std::size_t batch = 64;
  double learning_rate = 1e-2;
  std::uint64_t seed = fuzzy::kDefaultSeed;
};
/// Normalisation from the data (mean, 2·std), seeded init at the base gains, Adam.
/// Returns the trained tuner; `loss` receives the loss history.
fuzzy::GainTuner train_network(const fuzzy::Dataset& data, fuzzy::FuzzyType type, const NetOptions& opt,
                               std::vector<double>* loss = nullptr);

}  // namespace hil::train
