#include "hil/fuzzy/tuner.h"

#include <cmath>
#include <stdexcept>
#include <utility>

#include "format.h"

namespace hil::fuzzy {

namespace {

std::vector<Problem> base_gain_problems(const hil::Gains& base) {
  std::vector<Problem> p;
  for (std::size_t k = 0; k < kGainCount; ++k) {
    const double v = gain_value(base, k);
    if (!std::isfinite(v) || !(v > 0.0))
      p.push_back({std::string("base_gains.") + gain_name(k), detail::fmt(v),
                   "must be finite and > 0 (Hurwitz surfaces, positive eps/phi)"});
  }
  return p;
}

Network build_network(const TunerConfig& c) {
  const auto p = c.validate();
  if (!p.empty()) throw std::invalid_argument("fuzzy tuner config: " + describe(p));
  NetworkConfig nc{c.shape, c.normalisation, c.limits, c.reducer};
  Network net(std::move(nc));
  InitOptions init = c.init;
  init.consequent_centre.resize(net.n_outputs());
  for (Eigen::Index k = 0; k < net.n_outputs(); ++k) {
    const auto uk = static_cast<std::size_t>(k);
    init.consequent_centre(k) = gain_to_output(c.gain_ranges.range[uk], gain_value(c.base_gains, uk));
  }
  initialise(net, init);
  return net;
}

}  // namespace

std::vector<Problem> TunerConfig::validate() const {
  std::vector<Problem> p = NetworkConfig{shape, normalisation, limits, reducer}.validate();
  if (shape.n_outputs != 5 && shape.n_outputs != kGainCount)
    p.push_back({"shape.n_outputs", detail::fmt(shape.n_outputs),
                 "a tuner has 5 (lambda1..5) or 9 (+ eps/phi) outputs"});
  auto add = [&p](const std::vector<Problem>& q) { p.insert(p.end(), q.begin(), q.end()); };
  add(gain_ranges.validate());
  add(base_gain_problems(base_gains));
  add(init.validate());
  add(online.validate());
  return p;
}

GainTuner::GainTuner(const TunerConfig& config)
    : net_(build_network(config)),
      ranges_(config.gain_ranges),
      base_(config.base_gains),
      online_(config.online),
      trainer_(net_) {
  finish_construction();
}

GainTuner::GainTuner(WeightsFile weights, OnlineOptions online)
    : net_(std::move(weights.network)),
      ranges_(weights.gain_ranges),
      base_(weights.base_gains),
      online_(online),
      trainer_(net_) {
  auto p = online_.validate();
  const auto r = ranges_.validate();
  p.insert(p.end(), r.begin(), r.end());
  const auto b = base_gain_problems(base_);
  p.insert(p.end(), b.begin(), b.end());
  if (net_.shape().n_outputs != 5 && net_.shape().n_outputs != kGainCount)
    p.push_back({"shape.n_outputs", detail::fmt(net_.shape().n_outputs),
                 "a tuner has 5 (lambda1..5) or 9 (+ eps/phi) outputs"});
  if (!p.empty()) throw std::invalid_argument("fuzzy tuner: " + describe(p));
  finish_construction();
}

GainTuner GainTuner::from_file(const std::string& path, OnlineOptions online) {
  return GainTuner(load_weights(path), online);
}

void GainTuner::finish_construction() {
  const Eigen::Index K = net_.n_outputs();
  x_.setZero(net_.n_inputs());
  y_prev_.setZero(K);
  y_reset_.setZero(K);
  dJ_dy_.setZero(K);
  for (Eigen::Index k = 0; k < K; ++k) {
    const auto uk = static_cast<std::size_t>(k);
    y_reset_(k) = gain_to_output(ranges_.range[uk], gain_value(base_, uk));
  }
  reset();
}

void GainTuner::reset() noexcept {
  y_prev_ = y_reset_;
  last_ = base_;
  last_.gains_seq = seq_;
  last_ok_ = false;
}

hil::Gains GainTuner::update(const Eigen::Ref<const Eigen::VectorXd>& external_inputs) noexcept {
  return update(external_inputs.data());
}

hil::Gains GainTuner::update(const double* external_inputs) noexcept {
  const auto& shape = net_.shape();
  const auto ne = static_cast<Eigen::Index>(shape.n_external);
  for (Eigen::Index j = 0; j < ne; ++j) {
    const double v = external_inputs[j];
    if (!std::isfinite(v)) {
      ++rejected_;
      last_ok_ = false;
      return last_;
    }
    x_(j) = v;
  }
  for (std::size_t r = 0; r < shape.recurrent_outputs.size(); ++r)
    x_(ne + static_cast<Eigen::Index>(r)) = y_prev_(static_cast<Eigen::Index>(shape.recurrent_outputs[r]));

  const Eigen::VectorXd& y = net_.evaluate(x_.data());
  if (!y.allFinite()) {
    ++rejected_;
    last_ok_ = false;
    return last_;
  }
  y_prev_ = y;
  hil::Gains g = map_to_gains(ranges_, y.data(), shape.n_outputs, base_);
  g.gains_seq = ++seq_;
  last_ = g;
  last_ok_ = true;
  return g;
}

OnlineStepResult GainTuner::learn(const double* dJ_dy) noexcept {
  if (!online_.enabled || !last_ok_) return {};
  return trainer_.step(net_, dJ_dy, online_);
}

OnlineStepResult GainTuner::learn_from_gain_error(const double* dJ_dgain) noexcept {
  if (!online_.enabled || !last_ok_) return {};
  // The network's output of the last update is still in y_prev_.
  for (Eigen::Index k = 0; k < net_.n_outputs(); ++k)
    dJ_dy_(k) = dJ_dgain[k] * map_output_derivative(ranges_.range[static_cast<std::size_t>(k)], y_prev_(k));
  return trainer_.step(net_, dJ_dy_.data(), online_);
}

void GainTuner::save(const std::string& path) const { save_weights(path, net_, ranges_, base_); }

}  // namespace hil::fuzzy
