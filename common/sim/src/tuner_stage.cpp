#include "hil/sim/tuner_stage.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

namespace hil::sim {
namespace fs = std::filesystem;

void tuner_inputs(const PlantState& state, const ForceDemand& demand, double out[kTunerInputCount]) {
  out[0] = demand.s;
  out[1] = state.f_a_n - demand.f_d_n;
  out[2] = state.ddz_s_mps2;
}

void online_cost_gradient(const PlantState& state, const Gains& g, double period_s,
                          double out[fuzzy::kLambdaCount]) noexcept {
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
  for (std::size_t i = 0; i < fuzzy::kLambdaCount; ++i) {
    if (!std::isfinite(out[i])) out[i] = 0.0;
  }
}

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

namespace {
fuzzy::GainTuner load(const config::TunerConfig& config, config::ControllerMode mode) {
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
  if (t.shape().n_external != kTunerInputCount) {
    throw std::invalid_argument("controller.tuner.weights: " + config.weights + " expects " +
                                std::to_string(t.shape().n_external) + " inputs, the tuner stage provides " +
                                std::to_string(kTunerInputCount));
  }
  return t;
}
}  // namespace

TunerStage::TunerStage(const config::TunerConfig& config, config::ControllerMode mode)
    : tuner_(load(config, mode)), update_every_(config.update_every), last_(tuner_.base_gains()) {}

Gains TunerStage::update(const PlantState& state, const ForceDemand& demand, const ValveCommand&) {
  if (steps_++ % static_cast<std::uint64_t>(update_every_) == 0) {
    double u[kTunerInputCount];
    tuner_inputs(state, demand, u);
    last_ = tuner_.update(u);
    if (tuner_.online_enabled()) {
      const double period = have_last_update_ ? state.t_s - last_update_t_s_ : 1e-3;
      double dJ[fuzzy::kGainCount] = {};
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

}  // namespace hil::sim
