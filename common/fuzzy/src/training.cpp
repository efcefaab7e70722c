#include "hil/fuzzy/training.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "format.h"

namespace hil::fuzzy {

using detail::fmt;

// ------------------------------------------------------------------ random helpers

double uniform01(std::mt19937_64& rng) noexcept {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

std::uint64_t uniform_index(std::mt19937_64& rng, std::uint64_t n) noexcept {
  // Reject the top partial block of 2^64 so every residue is equally likely.
  const std::uint64_t limit = ~std::uint64_t{0} - (~std::uint64_t{0} % n + 1) % n;
  std::uint64_t x = rng();
  while (x > limit) x = rng();
  return x % n;
}

void shuffle_indices(std::vector<Eigen::Index>& idx, std::mt19937_64& rng) noexcept {
  for (std::size_t i = idx.size(); i > 1; --i) {
    const auto j = static_cast<std::size_t>(uniform_index(rng, i));
    std::swap(idx[i - 1], idx[j]);
  }
}

namespace {

bool finite_nonneg(double v) { return std::isfinite(v) && v >= 0.0; }
bool finite_pos(double v) { return std::isfinite(v) && v > 0.0; }

// g with g^n == m exactly, or 0.
std::size_t grid_levels(std::size_t m, std::size_t n) {
  if (n == 0 || m < 2) return 0;
  const auto g = static_cast<std::size_t>(std::llround(std::pow(static_cast<double>(m), 1.0 / static_cast<double>(n))));
  for (std::size_t cand = (g > 2 ? g - 1 : 2); cand <= g + 1; ++cand) {
    std::size_t p = 1;
    for (std::size_t j = 0; j < n && p <= m; ++j) p *= cand;
    if (p == m) return cand;
  }
  return 0;
}

}  // namespace

// ------------------------------------------------------------------ initialisation

std::vector<Problem> InitOptions::validate(const std::string& prefix) const {
  std::vector<Problem> p;
  if (!finite_pos(centre_range)) p.push_back({prefix + "centre_range", fmt(centre_range), "must be finite and > 0"});
  if (!finite_nonneg(sigma)) p.push_back({prefix + "sigma", fmt(sigma), "must be finite and >= 0 (0 = automatic)"});
  if (!finite_nonneg(fou_half_width))
    p.push_back({prefix + "fou_half_width", fmt(fou_half_width), "must be finite and >= 0"});
  if (!finite_nonneg(consequent_jitter))
    p.push_back({prefix + "consequent_jitter", fmt(consequent_jitter), "must be finite and >= 0"});
  if (!finite_nonneg(consequent_half_width))
    p.push_back({prefix + "consequent_half_width", fmt(consequent_half_width), "must be finite and >= 0"});
  if (!finite_pos(sigma_w)) p.push_back({prefix + "sigma_w", fmt(sigma_w), "must be finite and > 0"});
  for (Eigen::Index k = 0; k < consequent_centre.size(); ++k)
    if (!std::isfinite(consequent_centre(k)))
      p.push_back({prefix + "consequent_centre[" + std::to_string(k) + "]", fmt(consequent_centre(k)),
                   "must be finite"});
  return p;
}

void initialise(Network& net, const InitOptions& o) {
  auto problems = o.validate();
  if (o.consequent_centre.size() != 0 && o.consequent_centre.size() != net.n_outputs())
    problems.push_back({"init.consequent_centre", "size " + std::to_string(o.consequent_centre.size()),
                        "needs one entry per output (" + std::to_string(net.n_outputs()) + ")"});
  if (!problems.empty()) throw std::invalid_argument("fuzzy init: " + describe(problems));

  const Eigen::Index n = net.n_inputs();
  const Eigen::Index m = net.n_rules();
  const Eigen::Index K = net.n_outputs();
  const bool t1 = net.is_type1();
  const double R = o.centre_range;
  const auto un = static_cast<std::size_t>(n);
  const auto um = static_cast<std::size_t>(m);

  // Width: one spacing of the (possibly virtual) grid with round(m^(1/n)) levels,
  // so neighbouring rules overlap at about exp(-1) of their peak.
  const std::size_t g = grid_levels(um, un);
  const double eff_levels = std::max(
      2.0, std::round(std::pow(static_cast<double>(m), 1.0 / static_cast<double>(std::max<Eigen::Index>(n, 1)))));
  double sigma = o.sigma > 0.0 ? o.sigma : 2.0 * R / (eff_levels - 1.0);
  sigma = std::max(sigma, net.config().limits.sigma_min);
  const double half_fou = t1 ? 0.0 : o.fou_half_width * sigma;

  std::mt19937_64 rng(o.seed);
  Eigen::MatrixXd centre(n, m);
  if (g >= 2) {
    const double spacing = 2.0 * R / static_cast<double>(g - 1);
    for (Eigen::Index i = 0; i < m; ++i) {
      auto rest = static_cast<std::size_t>(i);
      for (Eigen::Index j = 0; j < n; ++j) {
        centre(j, i) = -R + static_cast<double>(rest % g) * spacing;
        rest /= g;
      }
    }
  } else {
    std::vector<Eigen::Index> perm(um);
    const double spacing = m > 1 ? 2.0 * R / static_cast<double>(m - 1) : 0.0;
    for (Eigen::Index j = 0; j < n; ++j) {
      for (std::size_t i = 0; i < um; ++i) perm[i] = static_cast<Eigen::Index>(i);
      shuffle_indices(perm, rng);
      for (Eigen::Index i = 0; i < m; ++i)
        centre(j, i) = m > 1 ? -R + static_cast<double>(perm[static_cast<std::size_t>(i)]) * spacing : 0.0;
    }
  }

  Eigen::VectorXd theta = net.parameters();
  for (Eigen::Index i = 0; i < m; ++i)
    for (Eigen::Index j = 0; j < n; ++j) {
      theta(net.param_index(ParamKind::c1, j, i)) = centre(j, i) - half_fou;
      theta(net.param_index(ParamKind::c2, j, i)) = centre(j, i) + half_fou;
      theta(net.param_index(ParamKind::sigma, j, i)) = sigma;
    }
  const double half_w = t1 ? 0.0 : o.consequent_half_width;
  const double sw = std::max(o.sigma_w, net.config().limits.sigma_w_min);
  for (Eigen::Index k = 0; k < K; ++k)
    for (Eigen::Index i = 0; i < m; ++i) {
      const double c0 = o.consequent_centre.size() == K ? o.consequent_centre(k) : 0.0;
      const double c = c0 + o.consequent_jitter * (2.0 * uniform01(rng) - 1.0);
      theta(net.param_index(ParamKind::cw1, i, k)) = c - half_w;
      theta(net.param_index(ParamKind::cw2, i, k)) = c + half_w;
      theta(net.param_index(ParamKind::sigma_w, i, k)) = sw;
    }
  net.set_parameters(theta);
}

// ------------------------------------------------------------------ data

Dataset make_sequence_dataset(const NetworkShape& shape, const Eigen::MatrixXd& external,
                              const Eigen::MatrixXd& targets, const Eigen::VectorXd& initial_output) {
  const auto ne = static_cast<Eigen::Index>(shape.n_external);
  const auto K = static_cast<Eigen::Index>(shape.n_outputs);
  std::vector<Problem> p;
  if (external.rows() != ne)
    p.push_back({"external", "rows " + std::to_string(external.rows()), "needs n_external rows"});
  if (targets.rows() != K) p.push_back({"targets", "rows " + std::to_string(targets.rows()), "needs n_outputs rows"});
  if (targets.cols() != external.cols())
    p.push_back({"targets", "cols " + std::to_string(targets.cols()), "needs as many samples as external"});
  if (initial_output.size() != K)
    p.push_back({"initial_output", "size " + std::to_string(initial_output.size()), "needs n_outputs entries"});
  for (std::size_t r = 0; r < shape.recurrent_outputs.size(); ++r)
    if (static_cast<Eigen::Index>(shape.recurrent_outputs[r]) >= K)
      p.push_back({"shape.recurrent_outputs", fmt(shape.recurrent_outputs[r]), "must be < n_outputs"});
  if (!p.empty()) throw std::invalid_argument("fuzzy dataset: " + describe(p));

  const auto n_in = static_cast<Eigen::Index>(shape.n_inputs());
  Dataset d;
  d.inputs.resize(n_in, external.cols());
  d.targets = targets;
  for (Eigen::Index t = 0; t < external.cols(); ++t) {
    d.inputs.col(t).head(ne) = external.col(t);
    for (std::size_t r = 0; r < shape.recurrent_outputs.size(); ++r) {
      const auto k = static_cast<Eigen::Index>(shape.recurrent_outputs[r]);
      d.inputs(ne + static_cast<Eigen::Index>(r), t) = t == 0 ? initial_output(k) : targets(k, t - 1);
    }
  }
  return d;
}

double mse(Network& net, const Dataset& data) {
  double sum = 0.0;
  for (Eigen::Index s = 0; s < data.inputs.cols(); ++s) {
    const Eigen::VectorXd& y = net.evaluate(data.inputs.col(s).data());
    sum += (y - data.targets.col(s)).squaredNorm();
  }
  const double count = static_cast<double>(data.inputs.cols() * net.n_outputs());
  return count > 0.0 ? sum / count : 0.0;
}

// ------------------------------------------------------------------ offline

std::vector<Problem> OfflineOptions::validate(const std::string& prefix) const {
  std::vector<Problem> p;
  if (!finite_pos(learning_rate)) p.push_back({prefix + "learning_rate", fmt(learning_rate), "must be finite and > 0"});
  if (batch_size < 1) p.push_back({prefix + "batch_size", fmt(batch_size), "must be >= 1"});
  if (!(beta1 >= 0.0 && beta1 < 1.0)) p.push_back({prefix + "beta1", fmt(beta1), "must be in [0, 1)"});
  if (!(beta2 >= 0.0 && beta2 < 1.0)) p.push_back({prefix + "beta2", fmt(beta2), "must be in [0, 1)"});
  if (!finite_pos(adam_epsilon)) p.push_back({prefix + "adam_epsilon", fmt(adam_epsilon), "must be finite and > 0"});
  return p;
}

std::vector<double> train_offline(Network& net, const Dataset& data, const OfflineOptions& o) {
  auto problems = o.validate();
  if (data.inputs.rows() != net.n_inputs())
    problems.push_back({"data.inputs", "rows " + std::to_string(data.inputs.rows()),
                        "needs one row per network input (" + std::to_string(net.n_inputs()) + ")"});
  if (data.targets.rows() != net.n_outputs())
    problems.push_back({"data.targets", "rows " + std::to_string(data.targets.rows()),
                        "needs one row per network output (" + std::to_string(net.n_outputs()) + ")"});
  if (data.targets.cols() != data.inputs.cols() || data.inputs.cols() < 1)
    problems.push_back({"data", "samples " + std::to_string(data.inputs.cols()) + "/" +
                                    std::to_string(data.targets.cols()),
                        "inputs and targets need the same, non-zero number of columns"});
  if (!problems.empty()) throw std::invalid_argument("fuzzy offline training: " + describe(problems));

  const Eigen::Index S = data.inputs.cols();
  const Eigen::Index K = net.n_outputs();
  const Eigen::Index P = net.n_parameters();
  const auto B = std::min<Eigen::Index>(static_cast<Eigen::Index>(o.batch_size), S);

  std::vector<Eigen::Index> idx(static_cast<std::size_t>(S));
  for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = static_cast<Eigen::Index>(i);
  std::mt19937_64 rng(o.seed);

  Eigen::VectorXd grad(P), m1 = Eigen::VectorXd::Zero(P), m2 = Eigen::VectorXd::Zero(P), delta(P), dJ(K);
  std::vector<double> history;
  history.reserve(o.epochs + 1);
  history.push_back(mse(net, data));

  double b1t = 1.0;  // beta1^t, beta2^t for Adam's bias correction
  double b2t = 1.0;
  for (std::size_t epoch = 0; epoch < o.epochs; ++epoch) {
    shuffle_indices(idx, rng);
    for (Eigen::Index start = 0; start < S; start += B) {
      const Eigen::Index nb = std::min(B, S - start);
      grad.setZero();
      const double scale = 2.0 / static_cast<double>(nb * K);  // d/dy of the batch MSE
      for (Eigen::Index q = 0; q < nb; ++q) {
        const Eigen::Index s = idx[static_cast<std::size_t>(start + q)];
        const Eigen::VectorXd& y = net.evaluate(data.inputs.col(s).data());
        dJ = scale * (y - data.targets.col(s));
        (void)net.accumulate_gradient(dJ, grad);  // always valid: evaluated just above
      }
      if (!grad.allFinite()) continue;  // a non-finite batch must not poison the weights
      if (o.optimiser == Optimiser::adam) {
        b1t *= o.beta1;
        b2t *= o.beta2;
        m1 = o.beta1 * m1 + (1.0 - o.beta1) * grad;
        m2 = o.beta2 * m2 + (1.0 - o.beta2) * grad.cwiseAbs2();
        const double c1 = 1.0 / (1.0 - b1t);
        const double c2 = 1.0 / (1.0 - b2t);
        delta = -o.learning_rate * (c1 * m1).cwiseQuotient(((c2 * m2).cwiseSqrt().array() + o.adam_epsilon).matrix());
      } else {
        delta = -o.learning_rate * grad;
      }
      net.apply_step(delta);
    }
    history.push_back(mse(net, data));
  }
  return history;
}

// ------------------------------------------------------------------ online

std::vector<Problem> OnlineOptions::validate(const std::string& prefix) const {
  std::vector<Problem> p;
  if (!finite_pos(learning_rate)) p.push_back({prefix + "learning_rate", fmt(learning_rate), "must be finite and > 0"});
  if (!finite_pos(max_step)) p.push_back({prefix + "max_step", fmt(max_step), "must be finite and > 0"});
  return p;
}

OnlineTrainer::OnlineTrainer(const Network& net)
    : grad_(Eigen::VectorXd::Zero(net.n_parameters())), before_(Eigen::VectorXd::Zero(net.n_parameters())) {}

OnlineStepResult OnlineTrainer::step(Network& net, const double* dJ_dy, const OnlineOptions& o) noexcept {
  OnlineStepResult res;
  if (!o.enabled || grad_.size() != net.n_parameters()) return res;
  grad_.setZero();
  if (!net.accumulate_gradient(Eigen::Map<const Eigen::VectorXd>(dJ_dy, net.n_outputs()), grad_)) return res;
  if (!grad_.allFinite()) return res;
  grad_ *= -o.learning_rate;
  const double biggest = grad_.cwiseAbs().maxCoeff();
  if (biggest > o.max_step) {
    grad_ *= o.max_step / biggest;  // keep the direction, bound the size
    res.clipped = true;
  }
  before_ = net.parameters();
  net.apply_step(grad_);
  res.applied = true;
  res.max_change = (net.parameters() - before_).cwiseAbs().maxCoeff();
  return res;
}

}  // namespace hil::fuzzy
