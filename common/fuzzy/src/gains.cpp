#include "hil/fuzzy/gains.h"

#include <algorithm>
#include <cmath>

#include "format.h"

namespace hil::fuzzy {

namespace {
constexpr std::array<const char*, kGainCount> kNames = {
    "lambda1", "lambda2", "lambda3", "lambda4", "lambda5", "eps_force", "phi_force", "eps_valve", "phi_valve"};
}

const char* gain_name(std::size_t index) noexcept { return index < kGainCount ? kNames[index] : "?"; }

double gain_value(const hil::Gains& g, std::size_t index) noexcept {
  switch (index) {
    case 0: return g.lambda1;
    case 1: return g.lambda2;
    case 2: return g.lambda3;
    case 3: return g.lambda4;
    case 4: return g.lambda5;
    case 5: return g.eps_force;
    case 6: return g.phi_force;
    case 7: return g.eps_valve;
    case 8: return g.phi_valve;
    default: return 0.0;
  }
}

void set_gain_value(hil::Gains& g, std::size_t index, double v) noexcept {
  switch (index) {
    case 0: g.lambda1 = v; break;
    case 1: g.lambda2 = v; break;
    case 2: g.lambda3 = v; break;
    case 3: g.lambda4 = v; break;
    case 4: g.lambda5 = v; break;
    case 5: g.eps_force = v; break;
    case 6: g.phi_force = v; break;
    case 7: g.eps_valve = v; break;
    case 8: g.phi_valve = v; break;
    default: break;
  }
}

std::vector<Problem> GainRanges::validate(const std::string& prefix) const {
  std::vector<Problem> p;
  for (std::size_t k = 0; k < kGainCount; ++k) {
    const GainRange& r = range[k];
    const std::string key = prefix + kNames[k];
    if (!std::isfinite(r.lo) || !(r.lo > 0.0))
      p.push_back({key + ".lo", detail::fmt(r.lo), "must be finite and > 0 (keeps the surface Hurwitz)"});
    if (!std::isfinite(r.hi) || !(r.hi > r.lo))
      p.push_back({key + ".hi", detail::fmt(r.hi), "must be finite and > lo (" + detail::fmt(r.lo) + ")"});
  }
  return p;
}

double logistic(double y) noexcept {
  // Two branches so exp() only ever sees a non-positive argument: no overflow.
  if (y >= 0.0) return 1.0 / (1.0 + std::exp(-y));
  const double e = std::exp(y);
  return e / (1.0 + e);
}

double map_output(const GainRange& r, double y) noexcept {
  const double s = std::isnan(y) ? 0.5 : logistic(y);
  double g = 0.0;
  if (r.scale == GainScale::log) {
    g = r.lo * std::pow(r.hi / r.lo, s);
  } else {
    g = r.lo + (r.hi - r.lo) * s;
  }
  // Rounding may step a hair outside [lo, hi]; the bound is the guarantee.
  return std::clamp(g, r.lo, r.hi);
}

double map_output_derivative(const GainRange& r, double y) noexcept {
  if (std::isnan(y)) return 0.0;
  const double s = logistic(y);
  const double ds = s * (1.0 - s);
  if (r.scale == GainScale::log) return map_output(r, y) * std::log(r.hi / r.lo) * ds;
  return (r.hi - r.lo) * ds;
}

double gain_to_output(const GainRange& r, double gain) noexcept {
  double s = 0.5;
  if (std::isfinite(gain)) {
    s = (r.scale == GainScale::log) ? std::log(std::max(gain, r.lo) / r.lo) / std::log(r.hi / r.lo)
                                    : (gain - r.lo) / (r.hi - r.lo);
  }
  s = std::clamp(s, 1e-9, 1.0 - 1e-9);
  return std::log(s / (1.0 - s));
}

hil::Gains map_to_gains(const GainRanges& ranges, const double* y, std::size_t n_outputs,
                        const hil::Gains& base) noexcept {
  hil::Gains g = base;
  const std::size_t n = std::min(n_outputs, kGainCount);
  for (std::size_t k = 0; k < n; ++k) set_gain_value(g, k, map_output(ranges.range[k], y[k]));
  return g;
}

bool gains_admissible(const hil::Gains& g) noexcept {
  for (std::size_t k = 0; k < kGainCount; ++k) {
    const double v = gain_value(g, k);
    if (!std::isfinite(v) || !(v > 0.0)) return false;
  }
  return true;
}

}  // namespace hil::fuzzy
