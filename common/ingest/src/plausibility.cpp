#include "hil/ingest/plausibility.h"

#include <algorithm>
#include <cmath>

#include "hil/model/sensor_model.h"

namespace hil::ingest {

namespace {

constexpr std::size_t ch(SensorChannel c) { return static_cast<std::size_t>(c); }

/// The gap check, for every frame that arrives (checked or rejected): the
/// frames skipped since the last one seen (0 undetected, at the first, or for
/// a stale frame), and `seq` becomes the last one seen.
std::uint64_t see_frame(bool detect, bool& have_seen, std::uint64_t& last_seen, std::uint64_t seq) noexcept {
  const std::uint64_t missing = detect && have_seen && seq > last_seen + 1 ? seq - last_seen - 1 : 0;
  if (!have_seen || seq > last_seen) {
    last_seen = seq;
    have_seen = true;
  }
  return missing;
}

/// The channels of a position/velocity pair (body: 0, wheel: 1).
constexpr SensorChannel kPos[2] = {SensorChannel::body_disp, SensorChannel::wheel_disp};
constexpr SensorChannel kVel[2] = {SensorChannel::body_vel, SensorChannel::wheel_vel};

}  // namespace

const char* key_of(PlausibilityCheck c) noexcept {
  switch (c) {
    case PlausibilityCheck::none: return "none";
    case PlausibilityCheck::rate: return "rate";
    case PlausibilityCheck::stuck: return "stuck";
    case PlausibilityCheck::mismatch: return "mismatch";
    case PlausibilityCheck::gap: return "gap";
  }
  return "unknown";
}

PlausibilityCheck main_finding(const PlausibilityFlags& f) noexcept {
  if (f.stuck != 0) return PlausibilityCheck::stuck;
  if (f.mismatch != 0) return PlausibilityCheck::mismatch;
  if (f.rate != 0) return PlausibilityCheck::rate;
  if (f.frames_missing != 0) return PlausibilityCheck::gap;
  return PlausibilityCheck::none;
}

Problems PlausibilityParams::validate(const std::string& prefix) const {
  Problems p;
  for (std::size_t i = 0; i < kSensorChannelCount; ++i) {
    const std::string k = prefix + "." + model::channel_name(static_cast<SensorChannel>(i)) + ".";
    const ChannelChecks& c = channels[i];
    require(p, std::isfinite(c.max_rate) && c.max_rate >= 0.0, k + "max_rate", c.max_rate,
            "must be finite and >= 0 (its unit per second; 0: off)");
    require(p, std::isfinite(c.stuck_band) && c.stuck_band >= 0.0, k + "stuck_band", c.stuck_band,
            "must be finite and >= 0 (its unit)");
    require(p, c.stuck_samples == 0 || c.stuck_samples >= 2, k + "stuck_samples", c.stuck_samples,
            "must be 0 (off) or >= 2 (one sample cannot be stuck)");
  }
  require(p, std::isfinite(velocity_mismatch_mps) && velocity_mismatch_mps >= 0.0, prefix + ".velocity_mismatch_mps",
          velocity_mismatch_mps, "must be finite and >= 0 m/s (0: off)");
  require(p, mismatch_samples >= 1, prefix + ".mismatch_samples", mismatch_samples, "must be >= 1");
  return p;
}

std::string describe_new_findings(const PlausibilityCounters& now, const PlausibilityCounters& before) {
  std::string out;
  auto add = [&out](const std::string& s) { out += (out.empty() ? "" : ", ") + s; };
  for (std::size_t i = 0; i < kSensorChannelCount; ++i) {
    const std::string name = model::channel_name(static_cast<SensorChannel>(i));
    if (const auto n = now.stuck_onsets[i] - before.stuck_onsets[i]; n > 0) {
      add(name + " stuck (" + std::to_string(n) + " onset(s))");
    }
    if (const auto n = now.rate_onsets[i] - before.rate_onsets[i]; n > 0) {
      add(name + " changing faster than its max_rate (" + std::to_string(n) + " onset(s))");
    }
  }
  if (const auto n = now.mismatch_onsets - before.mismatch_onsets; n > 0) {
    add("position and velocity disagree (" + std::to_string(n) + " onset(s))");
  }
  if (const auto n = now.gaps - before.gaps; n > 0) {
    add(std::to_string(n) + " frame gap(s) (" + std::to_string(now.frames_missing - before.frames_missing) +
        " frame(s) missing)");
  }
  return out;
}

Plausibility::Plausibility(const PlausibilityParams& params, double sample_period_s)
    : params_(params), dt_(sample_period_s) {
  Problems p = params_.validate();
  require(p, std::isfinite(sample_period_s) && sample_period_s > 0.0, "sim.rate_hz", 1.0 / sample_period_s,
          "gives no positive sample period");
  throw_if_any(p, "plausibility checks");
  enabled_ = params_.velocity_mismatch_mps > 0.0;
  for (const ChannelChecks& c : params_.channels) enabled_ = enabled_ || c.max_rate > 0.0 || c.stuck_samples > 0;
}

void Plausibility::reset() noexcept {
  have_prev_ = false;
  prev_seq_ = 0;
  have_seen_ = false;
  last_seen_seq_ = 0;
  stuck_run_ = {};
  mismatch_run_[0] = mismatch_run_[1] = 0;
  last_ = {};
  counters_ = {};
}

PlausibilityFlags Plausibility::check(std::uint64_t seq, const std::array<double, kSensorChannelCount>& v) noexcept {
  PlausibilityFlags f;
  const std::uint64_t step = have_prev_ && seq > prev_seq_ ? seq - prev_seq_ : 0;
  f.frames_missing = see_frame(params_.detect_gaps, have_seen_, last_seen_seq_, seq);
  for (std::size_t i = 0; i < kSensorChannelCount; ++i) {
    const ChannelChecks& c = params_.channels[i];
    if (c.max_rate > 0.0 && step > 0 &&
        std::abs(v[i] - prev_[i]) > c.max_rate * dt_ * static_cast<double>(step)) {
      f.rate |= 1U << i;
    }
    if (c.stuck_samples > 0) {
      // N consecutive frames: a gap (frames not seen) starts a new run.
      if (stuck_run_[i] > 0 && step == 1 && std::abs(v[i] - stuck_ref_[i]) <= c.stuck_band) {
        if (stuck_run_[i] < c.stuck_samples) ++stuck_run_[i];  // saturated: no wrap in a long run
      } else {
        stuck_ref_[i] = v[i];
        stuck_run_[i] = 1;
      }
      if (stuck_run_[i] >= c.stuck_samples) f.stuck |= 1U << i;
    }
  }
  if (params_.velocity_mismatch_mps > 0.0) {
    for (int pair = 0; pair < 2; ++pair) {
      const std::size_t z = ch(kPos[pair]), dz = ch(kVel[pair]);
      if (step != 1) {
        mismatch_run_[pair] = 0;  // no derivative across a gap (or at the first frame)
        continue;
      }
      const double from_position = (v[z] - prev_[z]) / dt_;
      const double measured = 0.5 * (v[dz] + prev_[dz]);
      const bool off = std::abs(from_position - measured) > params_.velocity_mismatch_mps;
      mismatch_run_[pair] = off ? std::min(mismatch_run_[pair] + 1, params_.mismatch_samples) : 0;
      if (mismatch_run_[pair] >= params_.mismatch_samples) f.mismatch |= (1U << z) | (1U << dz);
    }
  }
  counters_.rate_frames += f.rate != 0 ? 1 : 0;
  counters_.stuck_frames += f.stuck != 0 ? 1 : 0;
  counters_.mismatch_frames += f.mismatch != 0 ? 1 : 0;
  counters_.gaps += f.frames_missing > 0 ? 1 : 0;
  counters_.frames_missing += f.frames_missing;
  for (std::size_t i = 0; i < kSensorChannelCount; ++i) {
    const std::uint32_t bit = 1U << i;
    counters_.stuck_onsets[i] += (f.stuck & bit) != 0 && (last_.stuck & bit) == 0 ? 1 : 0;
    counters_.rate_onsets[i] += (f.rate & bit) != 0 && (last_.rate & bit) == 0 ? 1 : 0;
  }
  counters_.mismatch_onsets += f.mismatch != 0 && last_.mismatch == 0 ? 1 : 0;
  last_ = f;
  prev_ = v;
  prev_seq_ = seq;
  have_prev_ = true;
  return f;
}

PlausibilityFlags Plausibility::check_gap(std::uint64_t seq) noexcept {
  PlausibilityFlags f;
  f.frames_missing = see_frame(params_.detect_gaps, have_seen_, last_seen_seq_, seq);
  counters_.gaps += f.frames_missing > 0 ? 1 : 0;
  counters_.frames_missing += f.frames_missing;
  last_ = f;
  prev_seq_ = seq;
  have_prev_ = true;
  return f;
}

void Plausibility::note_rejected(std::uint64_t seq) noexcept {
  const std::uint64_t missing = see_frame(params_.detect_gaps, have_seen_, last_seen_seq_, seq);
  counters_.gaps += missing > 0 ? 1 : 0;
  counters_.frames_missing += missing;
}

}  // namespace hil::ingest
