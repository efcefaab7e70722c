// Ride metrics accumulator (see ride_metrics.h).
#include "hil/metrics/ride_metrics.h"

#include <array>
#include <charconv>
#include <cmath>
#include <stdexcept>

namespace hil::metrics {

namespace {

std::string fmt(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::array<char, 32> buf{};
  const auto res = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return std::string(buf.data(), res.ptr);
}

/// Running max of |v| that keeps a NaN once seen.
void track_peak(double& peak, double v) {
  const double a = std::abs(v);
  if (std::isnan(a) || a > peak) peak = a;
}

MetricsParams checked(const MetricsParams& p) {
  const auto problems = p.validate();
  if (!problems.empty()) {
    std::string msg = "invalid metrics parameters: ";
    for (std::size_t i = 0; i < problems.size(); ++i) {
      if (i > 0) msg += "; ";
      msg += problems[i].key + " = " + problems[i].value + ": " + problems[i].why;
    }
    throw std::invalid_argument(msg);
  }
  return p;
}

}  // namespace

std::vector<Problem> MetricsParams::validate() const {
  std::vector<Problem> out;
  const bool fs_ok = std::isfinite(sample_rate_hz) && sample_rate_hz >= kWkMinSampleRateHz &&
                     sample_rate_hz <= kWkMaxSampleRateHz;
  if (!fs_ok) {
    out.push_back({"metrics.sample_rate_hz", fmt(sample_rate_hz), "must be within [100, 100000] Hz"});
  }
  if (!std::isfinite(force_limit_n) || force_limit_n < 0.0) {
    out.push_back({"metrics.force_limit_n", fmt(force_limit_n), "must be >= 0 N (0 = no limit)"});
  }
  if (!std::isfinite(force_limit_fraction) || !(force_limit_fraction > 0.0) ||
      force_limit_fraction > 1.0) {
    out.push_back({"metrics.force_limit_fraction", fmt(force_limit_fraction),
                   "must be within (0, 1]"});
  }
  if (!std::isfinite(chatter_cutoff_hz) || !(chatter_cutoff_hz > 0.0) ||
      (fs_ok && !(chatter_cutoff_hz < 0.4 * sample_rate_hz))) {
    out.push_back({"metrics.chatter_cutoff_hz", fmt(chatter_cutoff_hz),
                   "must be > 0 Hz and < 0.4 sample_rate_hz"});
  }
  return out;
}

RideMetrics::RideMetrics(const MetricsParams& params)
    : p_(checked(params)),
      wk_(p_.sample_rate_hz),
      chatter_hp_(butterworth_highpass(p_.chatter_cutoff_hz, p_.sample_rate_hz)) {}

void RideMetrics::reset() noexcept {
  wk_.reset();
  chatter_state_ = {};
  n_ = 0;
  t_first_s_ = t_last_s_ = 0.0;
  sum_a2_ = peak_a_ = sum_wk2_ = sum_zs2_ = peak_zs_ = 0.0;
  max_travel_ = peak_tyre_ratio_ = peak_fa_ = 0.0;
  n_at_limit_ = 0;
  isv_first_ = isv_mean_ = isv_m2_ = sum_hp2_ = 0.0;
}

void RideMetrics::add(const RideSample& s) noexcept {
  if (n_ == 0) {
    t_first_s_ = s.t_s;
    isv_first_ = s.i_sv_m;
  }
  t_last_s_ = s.t_s;
  ++n_;

  sum_a2_ += s.body_accel_mps2 * s.body_accel_mps2;
  track_peak(peak_a_, s.body_accel_mps2);
  const double aw = wk_.step(s.body_accel_mps2);
  sum_wk2_ += aw * aw;
  sum_zs2_ += s.z_s_m * s.z_s_m;
  track_peak(peak_zs_, s.z_s_m);
  track_peak(max_travel_, s.susp_travel_m);
  if (s.tyre_load_static_n > 0.0) {
    track_peak(peak_tyre_ratio_, s.tyre_force_dyn_n / s.tyre_load_static_n);
  }
  track_peak(peak_fa_, s.f_a_n);
  if (p_.force_limit_n > 0.0 && std::abs(s.f_a_n) >= p_.force_limit_fraction * p_.force_limit_n) {
    ++n_at_limit_;
  }

  // Chattering: high-passed command power over its variance; the first value
  // is subtracted so the filter starts in its steady state.
  const double x = s.i_sv_m - isv_first_;
  const double delta = x - isv_mean_;
  isv_mean_ += delta / static_cast<double>(n_);
  isv_m2_ += delta * (x - isv_mean_);
  const Biquad& q = chatter_hp_;
  const double y = q.b0 * x + chatter_state_[0];
  chatter_state_[0] = q.b1 * x - q.a1 * y + chatter_state_[1];
  chatter_state_[1] = q.b2 * x - q.a2 * y;
  sum_hp2_ += y * y;
}

RideSummary RideMetrics::summary() const {
  RideSummary r;
  r.samples = n_;
  if (p_.force_limit_n > 0.0) r.time_at_force_limit_s = 0.0;
  if (n_ == 0) return r;
  const double n = static_cast<double>(n_);
  r.duration_s = n / p_.sample_rate_hz;
  r.t_first_s = t_first_s_;
  r.t_last_s = t_last_s_;
  r.rms_body_accel_mps2 = std::sqrt(sum_a2_ / n);
  r.peak_body_accel_mps2 = peak_a_;
  r.rms_wk_body_accel_mps2 = std::sqrt(sum_wk2_ / n);
  r.rms_z_s_m = std::sqrt(sum_zs2_ / n);
  r.peak_z_s_m = peak_zs_;
  r.max_susp_travel_m = max_travel_;
  r.peak_tyre_load_ratio = peak_tyre_ratio_;
  r.peak_f_a_n = peak_fa_;
  const double var = isv_m2_ / n;
  const double hp = sum_hp2_ / n;
  // A constant (or numerically constant) command does not chatter.
  r.chattering_index = (var > 0.0 && std::isfinite(var)) ? hp / var : (std::isnan(var) ? var : 0.0);
  if (p_.force_limit_n > 0.0) r.time_at_force_limit_s = static_cast<double>(n_at_limit_) / p_.sample_rate_hz;
  return r;
}

std::vector<MetricEntry> metric_entries(const RideSummary& s) {
  std::vector<MetricEntry> e = {
      {"rms_body_accel_mps2", s.rms_body_accel_mps2, "m/s^2"},
      {"peak_body_accel_mps2", s.peak_body_accel_mps2, "m/s^2"},
      {"rms_wk_body_accel_mps2", s.rms_wk_body_accel_mps2, "m/s^2"},
      {"rms_z_s_m", s.rms_z_s_m, "m"},
      {"peak_z_s_m", s.peak_z_s_m, "m"},
      {"max_susp_travel_m", s.max_susp_travel_m, "m"},
      {"peak_tyre_load_ratio", s.peak_tyre_load_ratio, "1"},
      {"peak_f_a_n", s.peak_f_a_n, "N"},
      {"chattering_index", s.chattering_index, "1"},
  };
  if (s.time_at_force_limit_s) e.push_back({"time_at_force_limit_s", *s.time_at_force_limit_s, "s"});
  e.push_back({"duration_s", s.duration_s, "s"});
  e.push_back({"samples", static_cast<double>(s.samples), "1"});
  return e;
}

}  // namespace hil::metrics
