#include "hil/fuzzy/tuner_stage.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace hil::fuzzy {

void tuner_inputs(const PlantState& state, const ForceDemand& demand, double out[kTunerInputCount]) {
  out[0] = demand.s;
  out[1] = state.f_a_n - demand.f_d_n;
  out[2] = state.ddz_s_mps2;
}

void online_cost_gradient(const PlantState& state, const Gains& g, double period_s,
                          double out[kLambdaCount]) noexcept {
  const double x1 = state.z_s_m;
  const double x2 = state.dz_s_mps;
  const double x3 = state.ddz_s_mps2;
  const double s = g.lambda1 * x1 + g.lambda2 * x2 + g.lambda3 * x3;
  const double phi = g.phi_force;
  const double eta = g.eps_force;
  const bool inside = std::abs(s) < phi;
  const double sat = inside ? s / phi : (s > 0.0 ? 1.0 : -1.0);
  const double chi_eta_phi = inside ? eta / phi : 0.0;
  // (1/m_s) ∂ḟ_d/∂λ_i: the mass cancels against the T/m_s of the cost.
  const double inv_l3 = 1.0 / g.lambda3;
  const double d1 = -inv_l3 * (x2 + chi_eta_phi * x1);
  const double d2 = -inv_l3 * (x3 + chi_eta_phi * x2);
  const double d3 = inv_l3 * inv_l3 * (g.lambda1 * x2 + g.lambda2 * x3 + eta * sat) - inv_l3 * chi_eta_phi * x3;
  const double scale = x3 * period_s;  // z̈_s · T
  out[0] = scale * d1;
  out[1] = scale * d2;
  out[2] = scale * d3;
  out[3] = 0.0;
  out[4] = 0.0;
  for (std::size_t i = 0; i < kLambdaCount; ++i) {
    if (!std::isfinite(out[i])) out[i] = 0.0;
  }
}

TunerStage::TunerStage(GainTuner tuner, int update_every)
    : tuner_(std::move(tuner)), update_every_(std::max(1, update_every)), last_(tuner_.base_gains()) {
  if (tuner_.shape().n_external != kTunerInputCount) {
    throw std::invalid_argument("the tuner network expects " + std::to_string(tuner_.shape().n_external) +
                                " inputs, the tuner stage provides " + std::to_string(kTunerInputCount));
  }
}

Gains TunerStage::update(const PlantState& state, const ForceDemand& demand, const ValveCommand&) {
  if (steps_++ % static_cast<std::uint64_t>(update_every_) == 0) {
    double u[kTunerInputCount];
    tuner_inputs(state, demand, u);
    last_ = tuner_.update(u);
    if (tuner_.online_enabled()) {
      const double period = have_last_update_ ? state.t_s - last_update_t_s_ : 1e-3;
      double dJ[kGainCount] = {};
      online_cost_gradient(state, last_, period > 0.0 && std::isfinite(period) ? period : 1e-3, dJ);
      if (tuner_.learn_from_gain_error(dJ).applied) ++learn_steps_;
    }
    last_update_t_s_ = state.t_s;
    have_last_update_ = true;
  }
  last_.stamp = state.stamp;
  return last_;
}

void TunerStage::reset() {
  tuner_.reset();
  steps_ = 0;
  last_ = tuner_.base_gains();
  have_last_update_ = false;
}

}  // namespace hil::fuzzy
