#include "hil/fuzzy/network.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "format.h"
#include "hil/fuzzy/membership.h"

namespace hil::fuzzy {

using detail::fmt;
using detail::indexed;

namespace {

// Index types: Eigen wants Index (signed), shapes come as size_t. Shapes are
// bounded by validate(), so these conversions cannot overflow.
constexpr std::size_t kMaxDimension = 100000;

const char* antecedent_name(ParamKind kind) {
  switch (kind) {
    case ParamKind::c1: return "antecedents.c1";
    case ParamKind::c2: return "antecedents.c2";
    case ParamKind::sigma: return "antecedents.sigma";
    case ParamKind::cw1: return "consequents.cw1";
    case ParamKind::cw2: return "consequents.cw2";
    case ParamKind::sigma_w: return "consequents.sigma_w";
  }
  return "?";
}

}  // namespace

const char* to_string(FuzzyType type) noexcept { return type == FuzzyType::type1 ? "type1" : "type2"; }

// ------------------------------------------------------------------ validation

std::vector<Problem> NetworkShape::validate(const std::string& prefix) const {
  std::vector<Problem> p;
  if (n_rules < 1 || n_rules > kMaxDimension)
    p.push_back({prefix + "n_rules", fmt(n_rules), "must be in [1, 100000]"});
  if (n_outputs < 1 || n_outputs > kMaxDimension)
    p.push_back({prefix + "n_outputs", fmt(n_outputs), "must be in [1, 100000]"});
  if (n_external > kMaxDimension)
    p.push_back({prefix + "n_external", fmt(n_external), "must be <= 100000"});
  if (n_inputs() < 1)
    p.push_back({prefix + "n_external", fmt(n_external),
                 "the network needs at least one input (external or recurrent)"});
  for (std::size_t i = 0; i < recurrent_outputs.size(); ++i) {
    const std::string key = prefix + "recurrent_outputs[" + std::to_string(i) + "]";
    if (recurrent_outputs[i] >= n_outputs)
      p.push_back({key, fmt(recurrent_outputs[i]), "must be an output index < n_outputs"});
    for (std::size_t j = 0; j < i; ++j)
      if (recurrent_outputs[j] == recurrent_outputs[i])
        p.push_back({key, fmt(recurrent_outputs[i]), "duplicate recurrent output"});
  }
  return p;
}

InputNormalisation InputNormalisation::identity(std::size_t n) {
  const auto m = static_cast<Eigen::Index>(n);
  return {Eigen::VectorXd::Zero(m), Eigen::VectorXd::Ones(m)};
}

std::vector<Problem> InputNormalisation::validate(std::size_t n_inputs, const std::string& prefix) const {
  std::vector<Problem> p;
  if (offset.size() == 0 && scale.size() == 0) return p;  // identity
  const auto n = static_cast<Eigen::Index>(n_inputs);
  if (offset.size() != n)
    p.push_back({prefix + "offset", "size " + std::to_string(offset.size()),
                 "needs one entry per network input (" + std::to_string(n) + ")"});
  if (scale.size() != n)
    p.push_back({prefix + "scale", "size " + std::to_string(scale.size()),
                 "needs one entry per network input (" + std::to_string(n) + ")"});
  for (Eigen::Index j = 0; j < offset.size(); ++j)
    if (!std::isfinite(offset(j)))
      p.push_back({prefix + "offset[" + std::to_string(j) + "]", fmt(offset(j)), "must be finite"});
  for (Eigen::Index j = 0; j < scale.size(); ++j)
    if (!std::isfinite(scale(j)) || !(scale(j) > 0.0))
      p.push_back({prefix + "scale[" + std::to_string(j) + "]", fmt(scale(j)), "must be finite and > 0"});
  return p;
}

std::vector<Problem> ProjectionLimits::validate(const std::string& prefix) const {
  std::vector<Problem> p;
  if (!std::isfinite(sigma_min) || !(sigma_min > 0.0))
    p.push_back({prefix + "sigma_min", fmt(sigma_min), "must be finite and > 0"});
  if (!std::isfinite(sigma_w_min) || !(sigma_w_min > 0.0))
    p.push_back({prefix + "sigma_w_min", fmt(sigma_w_min), "must be finite and > 0"});
  return p;
}

std::vector<Problem> NetworkConfig::validate() const {
  std::vector<Problem> p = shape.validate();
  const auto n = normalisation.validate(shape.n_inputs());
  p.insert(p.end(), n.begin(), n.end());
  const auto l = limits.validate();
  p.insert(p.end(), l.begin(), l.end());
  return p;
}

// ------------------------------------------------------------------ construction

Network::Network(NetworkConfig config) : config_(std::move(config)) {
  const auto problems = config_.validate();
  if (!problems.empty()) throw std::invalid_argument("fuzzy network: " + describe(problems));
  if (config_.normalisation.offset.size() == 0)
    config_.normalisation = InputNormalisation::identity(config_.shape.n_inputs());

  n_in_ = static_cast<Eigen::Index>(config_.shape.n_inputs());
  n_rules_ = static_cast<Eigen::Index>(config_.shape.n_rules);
  n_out_ = static_cast<Eigen::Index>(config_.shape.n_outputs);
  const Eigen::Index a = n_in_ * n_rules_;
  const Eigen::Index c = n_rules_ * n_out_;
  off_[0] = 0;
  off_[1] = a;
  off_[2] = 2 * a;
  off_[3] = 3 * a;
  off_[4] = 3 * a + c;
  off_[5] = 3 * a + 2 * c;

  theta_.setZero(3 * a + 3 * c);
  theta_.segment(off_[2], a).setConstant(std::max(1.0, config_.limits.sigma_min));
  theta_.segment(off_[5], c).setConstant(std::max(1.0, config_.limits.sigma_w_min));

  inv_scale_ = config_.normalisation.scale.cwiseInverse();
  inv_sig2_.resize(n_in_, n_rules_);
  order_l_.resize(n_rules_, n_out_);
  order_r_.resize(n_rules_, n_out_);
  for (Eigen::Index k = 0; k < n_out_; ++k)
    for (Eigen::Index i = 0; i < n_rules_; ++i) {
      order_l_(i, k) = static_cast<int>(i);
      order_r_(i, k) = static_cast<int>(i);
    }
  y_sorted_l_.resize(n_rules_, n_out_);
  y_sorted_r_.resize(n_rules_, n_out_);
  sw_sorted_l_.resize(n_rules_, n_out_);
  sw_sorted_r_.resize(n_rules_, n_out_);

  u_.setZero(n_in_);
  e_upper_.setZero(n_rules_);
  e_lower_.setZero(n_rules_);
  f_upper_.setOnes(n_rules_);
  f_lower_.setOnes(n_rules_);
  upper_capped_.assign(static_cast<std::size_t>(n_rules_), 0);
  w_lo_.setZero(n_rules_);
  w_hi_.setZero(n_rules_);
  y_.setZero(n_out_);
  y_l_.setZero(n_out_);
  y_r_.setZero(n_out_);
  switch_l_.setOnes(n_out_);
  switch_r_.setOnes(n_out_);
  a_upper_.setZero(n_rules_);
  a_lower_.setZero(n_rules_);

  refresh_derived();
}

// ------------------------------------------------------------------ parameters

Eigen::Index Network::param_offset(ParamKind kind) const noexcept { return off_[static_cast<int>(kind)]; }

Eigen::Index Network::param_count(ParamKind kind) const noexcept {
  const int k = static_cast<int>(kind);
  return k < 3 ? n_in_ * n_rules_ : n_rules_ * n_out_;
}

Eigen::Index Network::param_index(ParamKind kind, Eigen::Index row, Eigen::Index col) const noexcept {
  const int k = static_cast<int>(kind);
  const Eigen::Index rows = k < 3 ? n_in_ : n_rules_;
  return off_[k] + col * rows + row;
}

Eigen::Map<const Eigen::MatrixXd> Network::block(ParamKind kind) const noexcept {
  const int k = static_cast<int>(kind);
  const Eigen::Index rows = k < 3 ? n_in_ : n_rules_;
  const Eigen::Index cols = k < 3 ? n_rules_ : n_out_;
  return {theta_.data() + off_[k], rows, cols};
}

std::vector<Problem> Network::check_parameters(const Eigen::Ref<const Eigen::VectorXd>& theta) const {
  std::vector<Problem> p;
  if (theta.size() != theta_.size()) {
    p.push_back({"parameters", "size " + std::to_string(theta.size()),
                 "expected " + std::to_string(theta_.size()) + " for this shape"});
    return p;
  }
  const bool t1 = is_type1();
  // Pairs (c1,c2) over inputs x rules, (cw1,cw2) over rules x outputs.
  auto check_pairs = [&](ParamKind lo_kind, ParamKind hi_kind, Eigen::Index rows, Eigen::Index cols) {
    const Eigen::Index lo = param_offset(lo_kind);
    const Eigen::Index hi = param_offset(hi_kind);
    for (Eigen::Index c = 0; c < cols; ++c)
      for (Eigen::Index r = 0; r < rows; ++r) {
        const Eigen::Index o = c * rows + r;
        const double a = theta(lo + o);
        const double b = theta(hi + o);
        // Reported as [row][col] in the file's layout: antecedents [input][rule], consequents [rule][output].
        if (!std::isfinite(a))
          p.push_back({indexed(antecedent_name(lo_kind), r, c), fmt(a), "must be finite"});
        if (!std::isfinite(b))
          p.push_back({indexed(antecedent_name(hi_kind), r, c), fmt(b), "must be finite"});
        if (std::isfinite(a) && std::isfinite(b)) {
          if (a > b)
            p.push_back({indexed(antecedent_name(lo_kind), r, c), fmt(a),
                         std::string("must be <= ") + antecedent_name(hi_kind) + " (" + fmt(b) + ")"});
          else if (t1 && a != b)
            p.push_back({indexed(antecedent_name(lo_kind), r, c), fmt(a),
                         std::string("a type-1 network needs it equal to ") + antecedent_name(hi_kind) +
                             " (" + fmt(b) + ")"});
        }
      }
  };
  auto check_floor = [&](ParamKind kind, Eigen::Index rows, Eigen::Index cols, double floor,
                         const char* floor_name) {
    const Eigen::Index o0 = param_offset(kind);
    for (Eigen::Index c = 0; c < cols; ++c)
      for (Eigen::Index r = 0; r < rows; ++r) {
        const double v = theta(o0 + c * rows + r);
        if (!std::isfinite(v) || !(v > 0.0))
          p.push_back({indexed(antecedent_name(kind), r, c), fmt(v), "must be finite and > 0"});
        else if (v < floor)
          p.push_back({indexed(antecedent_name(kind), r, c), fmt(v),
                       std::string("must be >= ") + floor_name + " (" + fmt(floor) + ")"});
      }
  };
  check_pairs(ParamKind::c1, ParamKind::c2, n_in_, n_rules_);
  check_floor(ParamKind::sigma, n_in_, n_rules_, config_.limits.sigma_min, "limits.sigma_min");
  check_pairs(ParamKind::cw1, ParamKind::cw2, n_rules_, n_out_);
  check_floor(ParamKind::sigma_w, n_rules_, n_out_, config_.limits.sigma_w_min, "limits.sigma_w_min");
  return p;
}

void Network::set_parameters(const Eigen::Ref<const Eigen::VectorXd>& theta) {
  const auto problems = check_parameters(theta);
  if (!problems.empty()) throw std::invalid_argument("fuzzy network parameters: " + describe(problems));
  theta_ = theta;
  refresh_derived();
}

void Network::apply_step(const Eigen::Ref<const Eigen::VectorXd>& delta) noexcept {
  theta_ += delta;
  project(theta_);
  refresh_derived();
}

void Network::project(Eigen::Ref<Eigen::VectorXd> theta) const noexcept {
  const bool t1 = is_type1();
  auto pairs = [&](ParamKind lo_kind, ParamKind hi_kind) {
    double* lo = theta.data() + param_offset(lo_kind);
    double* hi = theta.data() + param_offset(hi_kind);
    const Eigen::Index n = param_count(lo_kind);
    for (Eigen::Index i = 0; i < n; ++i) {
      // Midpoint: the closest (Euclidean) point of {a <= b} or of {a == b}.
      if (lo[i] > hi[i] || (t1 && lo[i] != hi[i])) {
        const double m = 0.5 * (lo[i] + hi[i]);
        lo[i] = m;
        hi[i] = m;
      }
    }
  };
  auto floor = [&](ParamKind kind, double f) {
    double* v = theta.data() + param_offset(kind);
    const Eigen::Index n = param_count(kind);
    for (Eigen::Index i = 0; i < n; ++i)
      if (v[i] < f) v[i] = f;
  };
  pairs(ParamKind::c1, ParamKind::c2);
  pairs(ParamKind::cw1, ParamKind::cw2);
  floor(ParamKind::sigma, config_.limits.sigma_min);
  floor(ParamKind::sigma_w, config_.limits.sigma_w_min);
}

void Network::refresh_derived() noexcept {
  forward_valid_ = false;  // sort orders and inverse widths change below
  const double* sigma = theta_.data() + off_[2];
  for (Eigen::Index i = 0; i < inv_sig2_.size(); ++i) inv_sig2_.data()[i] = 1.0 / (sigma[i] * sigma[i]);
  sort_orders();
}

void Network::sort_orders() noexcept {
  // Insertion sort starting from the previous order: after a small training
  // step the order is nearly sorted and this is O(m); std::sort would not be
  // faster for m <= 49 and insertion sort is guaranteed not to allocate.
  const double* cw1 = theta_.data() + off_[3];
  const double* cw2 = theta_.data() + off_[4];
  const double* sw = theta_.data() + off_[5];
  const Eigen::Index m = n_rules_;
  auto sort_col = [m](int* order, const double* key) {
    for (Eigen::Index p = 1; p < m; ++p) {
      const int r = order[p];
      const double v = key[r];
      Eigen::Index q = p;
      while (q > 0 && key[order[q - 1]] > v) {
        order[q] = order[q - 1];
        --q;
      }
      order[q] = r;
    }
  };
  for (Eigen::Index k = 0; k < n_out_; ++k) {
    int* ol = order_l_.col(k).data();
    int* orr = order_r_.col(k).data();
    sort_col(ol, cw1 + k * m);
    sort_col(orr, cw2 + k * m);
    for (Eigen::Index p = 0; p < m; ++p) {
      y_sorted_l_(p, k) = cw1[k * m + ol[p]];
      sw_sorted_l_(p, k) = sw[k * m + ol[p]];
      y_sorted_r_(p, k) = cw2[k * m + orr[p]];
      sw_sorted_r_(p, k) = sw[k * m + orr[p]];
    }
  }
}

// ------------------------------------------------------------------ forward pass

const Eigen::VectorXd& Network::evaluate(const Eigen::Ref<const Eigen::VectorXd>& raw_inputs) noexcept {
  return evaluate(raw_inputs.data());
}

const Eigen::VectorXd& Network::evaluate(const double* raw_inputs) noexcept {
  const double* c1 = theta_.data() + off_[0];
  const double* c2 = theta_.data() + off_[1];
  const double* offset = config_.normalisation.offset.data();
  for (Eigen::Index j = 0; j < n_in_; ++j) u_(j) = (raw_inputs[j] - offset[j]) * inv_scale_(j);

  // Layer 1-2, eq. (11)-(12): summed exponents of every rule.
  const double* is2 = inv_sig2_.data();
  for (Eigen::Index i = 0; i < n_rules_; ++i) {
    double eu = 0.0;
    double el = 0.0;
    const Eigen::Index base = i * n_in_;
    for (Eigen::Index j = 0; j < n_in_; ++j) {
      const double uj = u_(j);
      const double a = c1[base + j];
      const double b = c2[base + j];
      eu += distance_upper(uj, a, b) * is2[base + j];
      el += distance_lower(uj, a, b) * is2[base + j];
    }
    e_upper_(i) = eu;
    e_lower_(i) = el;
  }
  // Common shift: the best lower-firing rule gets f_lower = 1 (see header).
  double shift = e_lower_(0);
  for (Eigen::Index i = 1; i < n_rules_; ++i)
    if (e_lower_(i) < shift) shift = e_lower_(i);
  shift_ = shift;
  for (Eigen::Index i = 0; i < n_rules_; ++i) {
    const double ru = shift - e_upper_(i);
    const bool capped = ru > kMaxLogRatio;
    upper_capped_[static_cast<std::size_t>(i)] = capped ? 1 : 0;
    f_upper_(i) = std::exp(capped ? kMaxLogRatio : ru);
    f_lower_(i) = std::exp(shift - e_lower_(i));
  }

  // Layer 3 and type reduction, eq. (13)-(14), per output.
  const auto m = static_cast<std::size_t>(n_rules_);
  const std::span<const double> wl(w_lo_.data(), m);
  const std::span<const double> wu(w_hi_.data(), m);
  for (Eigen::Index k = 0; k < n_out_; ++k) {
    for (Eigen::Index p = 0; p < n_rules_; ++p) {
      const int r = order_l_(p, k);
      const double s = sw_sorted_l_(p, k);
      w_lo_(p) = f_lower_(r) * s;
      w_hi_(p) = f_upper_(r) * s;
    }
    const Endpoint left = reduce_left(config_.reducer, {y_sorted_l_.col(k).data(), m}, wl, wu);
    for (Eigen::Index p = 0; p < n_rules_; ++p) {
      const int r = order_r_(p, k);
      const double s = sw_sorted_r_(p, k);
      w_lo_(p) = f_lower_(r) * s;
      w_hi_(p) = f_upper_(r) * s;
    }
    const Endpoint right = reduce_right(config_.reducer, {y_sorted_r_.col(k).data(), m}, wl, wu);
    y_l_(k) = left.value;
    y_r_(k) = right.value;
    switch_l_(k) = static_cast<int>(left.switch_point);
    switch_r_(k) = static_cast<int>(right.switch_point);
    y_(k) = 0.5 * (left.value + right.value);
  }
  forward_valid_ = true;
  return y_;
}

// ------------------------------------------------------------------ gradient

bool Network::accumulate_gradient(const Eigen::Ref<const Eigen::VectorXd>& dJ_dy,
                                  Eigen::Ref<Eigen::VectorXd> grad) const noexcept {
  if (!forward_valid_) return false;
  const bool t1 = is_type1();
  double* g_all = grad.data();
  const Eigen::Index o_c1 = off_[0], o_c2 = off_[1], o_sig = off_[2];
  const Eigen::Index o_cw1 = off_[3], o_cw2 = off_[4], o_sw = off_[5];
  const Eigen::Index m = n_rules_;

  a_upper_.setZero();
  a_lower_.setZero();

  for (Eigen::Index k = 0; k < n_out_; ++k) {
    const double g = 0.5 * dJ_dy(k);  // y = (y_l + y_r)/2
    if (g == 0.0) continue;

    // Left endpoint: the first L sorted rules (ascending cw1) use f_upper.
    {
      const Eigen::Index L = switch_l_(k);
      double D = 0.0;
      for (Eigen::Index p = 0; p < m; ++p) {
        const int r = order_l_(p, k);
        D += (p < L ? f_upper_(r) : f_lower_(r)) * sw_sorted_l_(p, k);
      }
      const double inv_d = 1.0 / D;
      const double yl = y_l_(k);
      for (Eigen::Index p = 0; p < m; ++p) {
        const int r = order_l_(p, k);
        const bool up = p < L;
        const double f = up ? f_upper_(r) : f_lower_(r);
        const double w = f * sw_sorted_l_(p, k);
        const double dy_dw = (y_sorted_l_(p, k) - yl) * inv_d;
        const Eigen::Index ci = k * m + r;
        g_all[o_cw1 + ci] += g * w * inv_d;
        if (t1) g_all[o_cw2 + ci] += g * w * inv_d;
        g_all[o_sw + ci] += g * dy_dw * f;
        (up ? a_upper_(r) : a_lower_(r)) += g * dy_dw * w;  // = -dJ/d(exponent)
      }
    }
    // Right endpoint: the first R sorted rules (ascending cw2) use f_lower.
    {
      const Eigen::Index R = switch_r_(k);
      double D = 0.0;
      for (Eigen::Index p = 0; p < m; ++p) {
        const int r = order_r_(p, k);
        D += (p < R ? f_lower_(r) : f_upper_(r)) * sw_sorted_r_(p, k);
      }
      const double inv_d = 1.0 / D;
      const double yr = y_r_(k);
      for (Eigen::Index p = 0; p < m; ++p) {
        const int r = order_r_(p, k);
        const bool up = p >= R;
        const double f = up ? f_upper_(r) : f_lower_(r);
        const double w = f * sw_sorted_r_(p, k);
        const double dy_dw = (y_sorted_r_(p, k) - yr) * inv_d;
        const Eigen::Index ci = k * m + r;
        g_all[o_cw2 + ci] += g * w * inv_d;
        if (t1) g_all[o_cw1 + ci] += g * w * inv_d;
        g_all[o_sw + ci] += g * dy_dw * f;
        (up ? a_upper_(r) : a_lower_(r)) += g * dy_dw * w;
      }
    }
  }

  // Antecedents: e = sum_j d_j / sigma_j^2 and dJ/de = -a, so
  //   dJ/dc1 = 2 (u - c1)/sigma^2 * (a_upper [u < c1] + a_lower [u > mid])
  //   dJ/dc2 = 2 (u - c2)/sigma^2 * (a_upper [u > c2] + a_lower [u <= mid])
  //   dJ/dsigma = 2/sigma^3 * (a_upper d_upper + a_lower d_lower)
  const double* c1 = theta_.data() + o_c1;
  const double* c2 = theta_.data() + o_c2;
  const double* sigma = theta_.data() + o_sig;
  const double* is2 = inv_sig2_.data();
  for (Eigen::Index i = 0; i < m; ++i) {
    const double au = upper_capped_[static_cast<std::size_t>(i)] ? 0.0 : a_upper_(i);
    const double al = a_lower_(i);
    if (au == 0.0 && al == 0.0) continue;
    const Eigen::Index base = i * n_in_;
    for (Eigen::Index j = 0; j < n_in_; ++j) {
      const Eigen::Index idx = base + j;
      const double uj = u_(j);
      const double a = c1[idx];
      const double b = c2[idx];
      const double s2 = is2[idx];
      const double mid = 0.5 * (a + b);
      double coef_c1 = 0.0;
      double coef_c2 = 0.0;
      if (uj < a) coef_c1 += au;
      if (uj > b) coef_c2 += au;
      if (uj <= mid) coef_c2 += al; else coef_c1 += al;
      const double gc1 = 2.0 * s2 * (uj - a) * coef_c1;
      const double gc2 = 2.0 * s2 * (uj - b) * coef_c2;
      if (t1) {
        g_all[o_c1 + idx] += gc1 + gc2;
        g_all[o_c2 + idx] += gc1 + gc2;
      } else {
        g_all[o_c1 + idx] += gc1;
        g_all[o_c2 + idx] += gc2;
      }
      g_all[o_sig + idx] +=
          2.0 * s2 / sigma[idx] * (au * distance_upper(uj, a, b) + al * distance_lower(uj, a, b));
    }
  }
  return true;
}

}  // namespace hil::fuzzy
