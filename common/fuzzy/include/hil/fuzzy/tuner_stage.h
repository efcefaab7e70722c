#pragma once
/// @file tuner_stage.h
/// The fuzzy gain tuner as a rig stage: picks its inputs from the loop's
/// signals, runs the recurrent IT2 (or type-1) network, and proposes the
/// gains for the next step. Shared by `hil sim` and the tuner service
/// (loading the weights a scenario names: hil/sim/tuner_loading.h).
///
/// Inputs (documented in docs/model.md, "Tuner"), normalised by the weights
/// file's scales:
///   u1 = s            force-loop surface: how far the body is from the sliding motion
///   u2 = f_a − f_d    valve-loop force error [N]: how well the actuator follows
///   u3 = z̈_s          body acceleration [m/s²]: the comfort the gains are for
/// plus the network's own previous outputs (the recurrent inputs).
///
/// ## Online learning (controller.tuner.online)
///
/// After each tuner update the stage takes one bounded gradient step
/// (GainTuner::learn_from_gain_error, step clipped to tuner.max_step) on the
/// one-step cost
///
///   J = ½ z̈_s[k+1]²,   z̈_s[k+1] ≈ z̈_s[k] + (T/m_s) (ḟ_d(λ) − ḟ_d(λ_k))
///
/// i.e. the body acceleration one tuner period T ahead, with the change of
/// actuator force over that period taken from the force law (cascade
/// assumption f_a ≈ f_d, so m_s Δz̈_s ≈ Δf_a ≈ T Δḟ_d). From the force law
/// ḟ_d = −(m_s/λ3)(K + η sat(s/φ)), K = λ1 x2 + λ2 x3 + (λ3/m_s)(…λ-free…),
/// s = λ1 x1 + λ2 x2 + λ3 x3, χ = [|s| < φ], η ≈ ε_force:
///
///   ∂ḟ_d/∂λ1 = −(m_s/λ3) (x2 + χ (η/φ) x1)
///   ∂ḟ_d/∂λ2 = −(m_s/λ3) (x3 + χ (η/φ) x2)
///   ∂ḟ_d/∂λ3 =  (m_s/λ3²)(λ1 x2 + λ2 x3 + η sat(s/φ)) − (m_s/λ3) χ (η/φ) x3
///   ∂ḟ_d/∂λ4 = ∂ḟ_d/∂λ5 = 0
///
/// so dJ/dλ_i = z̈_s (T/m_s) ∂ḟ_d/∂λ_i, in which m_s cancels (no model mass
/// needed). Approximated / neglected: the valve loop's tracking error (f_a
/// follows f_d exactly over one period, hence λ4, λ5 get no gradient), the
/// midpoint correction of the sampled law (O(T)), the road-disturbance share of
/// η with a modelled z̈_u (η = ε_force is used), the effect of the gains on
/// later periods (one-step horizon: truncated back-propagation through time,
/// the recurrent inputs are treated as constants). T is measured from the
/// states' t_s between tuner updates (1 ms before the second update).

#include <memory>

#include "hil/core/signals.h"
#include "hil/fuzzy/tuner.h"

namespace hil::fuzzy {

inline constexpr int kTunerInputCount = 3;

/// The tuner's inputs for one step.
void tuner_inputs(const PlantState& state, const ForceDemand& demand, double out[kTunerInputCount]);

/// dJ/dλ1..λ5 of the documented one-step cost J = ½ z̈_s[k+1]² for gains `g`
/// acting over the next period `period_s` from `state` (see the file comment).
/// Real-time safe; all five entries are finite for admissible gains.
void online_cost_gradient(const PlantState& state, const Gains& g, double period_s,
                          double out[kLambdaCount]) noexcept;

class TunerStage {
 public:
  /// Runs `tuner` every `update_every` steps (>= 1).
  /// @throws std::invalid_argument if the network does not take kTunerInputCount inputs
  TunerStage(GainTuner tuner, int update_every);

  /// Proposes gains from step k's signals. Real-time safe.
  Gains update(const PlantState& state, const ForceDemand& demand, const ValveCommand& command);
  void reset();
  const GainTuner& tuner() const { return tuner_; }
  /// Online steps actually applied so far (0 with online learning off).
  std::uint64_t learn_steps() const { return learn_steps_; }

 private:
  GainTuner tuner_;
  int update_every_;
  std::uint64_t steps_ = 0;
  Gains last_;
  double last_update_t_s_ = 0.0;
  bool have_last_update_ = false;
  std::uint64_t learn_steps_ = 0;
};

}  // namespace hil::fuzzy
