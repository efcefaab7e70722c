#pragma once
/// @file tuner.h
/// GainTuner: the recurrent IT2 fuzzy network of section 4 wired as the
/// paper's gain scheduler. Each update maps the current external inputs
/// (chosen by the caller, e.g. surface values and errors) plus the network's
/// own previous outputs (eq. 12, the recurrent "+1" inputs) to a Hurwitz gain
/// set (eq. 16, 27) for both sliding surfaces.
///
///   inputs:  n_external raw values (units as configured by the caller; the
///            normalisation scales them to about [-1, 1])
///   state:   previous network output y(t-1) for the recurrent outputs
///   output:  hil::Gains with λ1..λ5 in their ranges (always > 0), eps/phi
///            tuned (9 outputs) or copied from base_gains (5 outputs)
///
/// Lifecycle: construct (allocates, validates, may throw) -> update() at the
/// control rate (real-time: no allocation, no exception, no logging, no lock)
/// -> optionally learn() after each update when online training is on ->
/// reset() between runs (recurrent state back to the base gains' output).
///
/// Bad samples: if an input or a network output is not finite, update()
/// returns the last good gains unchanged (same gains_seq), leaves the
/// recurrent state alone and counts the event (rejected_count()).

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

#include "hil/core/signals.h"
#include "hil/fuzzy/gains.h"
#include "hil/fuzzy/network.h"
#include "hil/fuzzy/problem.h"
#include "hil/fuzzy/training.h"
#include "hil/fuzzy/weights_io.h"

namespace hil::fuzzy {

/// The library's parameter struct: everything to build an untrained tuner.
struct TunerConfig {
  /// Default: 3 external inputs (the caller's choice, e.g. s, s_f and the body
  /// acceleration, each scaled by `normalisation`), 5 outputs (λ1..λ5), 9 rules,
  /// all outputs fed back, type 2.
  NetworkShape shape{3, 5, 9, {0, 1, 2, 3, 4}, FuzzyType::type2};
  InputNormalisation normalisation;  ///< empty = identity
  ProjectionLimits limits;
  Reducer reducer = Reducer::eiasc;
  GainRanges gain_ranges;
  /// Untuned gains (eps/phi with 5 outputs) and the starting point: the
  /// initial consequents are centred on the outputs that map to these gains,
  /// and reset() feeds those outputs back. Default: the paper's (37).
  hil::Gains base_gains;
  InitOptions init;       ///< consequent_centre is ignored (derived from base_gains)
  OnlineOptions online;

  /// Every problem (keys "shape.*", "normalisation.*", "limits.*", "gain_ranges.*",
  /// "base_gains.*", "init.*", "online.*"); n_outputs must be 5 or 9.
  [[nodiscard]] std::vector<Problem> validate() const;
};

class GainTuner {
 public:
  /// Untrained tuner with seeded initialisation (config.init.seed).
  /// @throws std::invalid_argument listing every problem of the config.
  explicit GainTuner(const TunerConfig& config);
  /// From loaded weights. @throws std::invalid_argument on bad options or a non-tuner shape.
  explicit GainTuner(WeightsFile weights, OnlineOptions online = {});
  /// load_weights(path) then the constructor above.
  [[nodiscard]] static GainTuner from_file(const std::string& path, OnlineOptions online = {});

  /// One tuning step; `external_inputs` has shape().n_external values. Real-time safe.
  hil::Gains update(const double* external_inputs) noexcept;
  hil::Gains update(const Eigen::Ref<const Eigen::VectorXd>& external_inputs) noexcept;

  /// One bounded online gradient step on dJ/dy (n_outputs values) for the last
  /// update(); at most one step per update (later calls are no-ops until the
  /// next update), no-op when online learning is off or the last update was
  /// rejected. Real-time safe.
  OnlineStepResult learn(const double* dJ_dy) noexcept;
  /// Same, with the error given per gain (dJ/dλ1.., in gain order): chained
  /// through the output mapping, dJ/dy_k = dJ/dg_k * dg_k/dy_k.
  OnlineStepResult learn_from_gain_error(const double* dJ_dgain) noexcept;

  /// Recurrent state back to the starting outputs, gains back to base, counters kept.
  void reset() noexcept;

  void set_online_enabled(bool on) noexcept { online_.enabled = on; }
  [[nodiscard]] bool online_enabled() const noexcept { return online_.enabled; }
  [[nodiscard]] const OnlineOptions& online_options() const noexcept { return online_; }

  [[nodiscard]] const Network& network() const noexcept { return net_; }
  /// Mutable access for offline training; call reset() afterwards.
  [[nodiscard]] Network& network() noexcept { return net_; }
  [[nodiscard]] const NetworkShape& shape() const noexcept { return net_.shape(); }
  [[nodiscard]] const GainRanges& gain_ranges() const noexcept { return ranges_; }
  [[nodiscard]] const hil::Gains& base_gains() const noexcept { return base_; }
  [[nodiscard]] const hil::Gains& last_gains() const noexcept { return last_; }
  /// Network output y(t-1) that the next update feeds back (all K outputs).
  [[nodiscard]] const Eigen::VectorXd& previous_output() const noexcept { return y_prev_; }
  [[nodiscard]] std::uint64_t rejected_count() const noexcept { return rejected_; }

  /// save_weights() of the current network. @throws std::invalid_argument on I/O failure.
  void save(const std::string& path) const;

 private:
  void finish_construction();

  Network net_;
  GainRanges ranges_;
  hil::Gains base_;
  OnlineOptions online_;
  OnlineTrainer trainer_;
  Eigen::VectorXd x_;         // full network input (external + recurrent)
  Eigen::VectorXd y_prev_;    // previous output, all K
  Eigen::VectorXd y_reset_;   // outputs that map to base_
  Eigen::VectorXd dJ_dy_;     // scratch for learn_from_gain_error
  hil::Gains last_;
  std::uint64_t seq_ = 0;
  std::uint64_t rejected_ = 0;
  bool last_ok_ = false;
};

}  // namespace hil::fuzzy
