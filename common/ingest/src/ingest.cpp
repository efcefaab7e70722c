#include "hil/ingest/ingest.h"

#include <cmath>

namespace hil::ingest {

std::array<ChannelRange, kSensorChannelCount> IngestParams::default_ranges() {
  // Physical plausibility for a passenger-car quarter car; beyond these a
  // sensor is broken or saturated, not measuring.
  return {{
      {-0.5, 0.5},       // body_disp m
      {-10.0, 10.0},     // body_vel m/s
      {-500.0, 500.0},   // body_accel m/s²
      {-0.5, 0.5},       // wheel_disp m
      {-20.0, 20.0},     // wheel_vel m/s
      {-2000.0, 2000.0}, // wheel_accel m/s²
      {-2e4, 2e4},       // actuator_force N
      {-0.01, 0.01},     // spool_pos m
  }};
}

Problems IngestParams::validate(const std::string& prefix) const {
  Problems p = calibration.validate(prefix + ".calibration");
  for (std::size_t i = 0; i < kSensorChannelCount; ++i) {
    const std::string key = prefix + ".ranges." + model::channel_name(static_cast<SensorChannel>(i));
    require(p, std::isfinite(ranges[i].min), key + ".min", ranges[i].min, "must be finite");
    require(p, std::isfinite(ranges[i].max), key + ".max", ranges[i].max, "must be finite");
    require(p, ranges[i].min < ranges[i].max, key + ".max", ranges[i].max, "must be greater than min");
  }
  require(p, tracker_alpha > 0.0 && tracker_alpha <= 1.0, prefix + ".tracker_alpha", tracker_alpha,
          "must be in (0, 1]");
  require(p, tracker_beta > 0.0 && tracker_beta <= 2.0, prefix + ".tracker_beta", tracker_beta,
          "must be in (0, 2]");
  require(p, std::isfinite(sample_period_s) && sample_period_s > 0.0, prefix + ".sample_period",
          sample_period_s, "must be finite and > 0 s");
  const Problems c = checks.validate(prefix + ".checks");
  p.insert(p.end(), c.begin(), c.end());
  require(p, checks.velocity_mismatch_mps == 0.0 || velocity_source == VelocitySource::measured,
          prefix + ".checks.velocity_mismatch_mps", checks.velocity_mismatch_mps,
          "needs measured velocities (ingest.velocity_source: measured): estimated ones follow the positions");
  if (velocity_source != VelocitySource::measured) {
    // The velocity channels are neither read nor range-checked then: a check on them would see anything.
    for (const SensorChannel vel : {SensorChannel::body_vel, SensorChannel::wheel_vel}) {
      const ChannelChecks& cc = checks.channels[static_cast<std::size_t>(vel)];
      const std::string key = prefix + ".checks." + model::channel_name(vel);
      require(p, cc.max_rate == 0.0, key + ".max_rate", cc.max_rate,
              "checks a velocity channel ingest does not read (velocity_source: estimated)");
      require(p, cc.stuck_samples == 0, key + ".stuck_samples", cc.stuck_samples,
              "checks a velocity channel ingest does not read (velocity_source: estimated)");
    }
  }
  return p;
}

Ingest::Ingest(const IngestParams& params)
    : params_((throw_if_any(params.validate(), "ingest parameters"), params)),
      plausibility_(params_.checks, params_.sample_period_s) {}

void Ingest::reset() {
  counters_ = {};
  last_good_ = {};
  have_frame_ = false;
  last_seq_ = 0;
  body_ = {};
  wheel_ = {};
  plausibility_.reset();
  last_flags_ = {};
}

double Ingest::track(Tracker& tr, double pos, double accel) const {
  const double dt = params_.sample_period_s;
  if (!tr.started) {
    tr = {pos, 0.0, true};
    return 0.0;
  }
  const double pos_pred = tr.pos + tr.vel * dt + 0.5 * accel * dt * dt;
  const double vel_pred = tr.vel + accel * dt;
  const double residual = pos - pos_pred;
  tr.pos = pos_pred + params_.tracker_alpha * residual;
  tr.vel = vel_pred + params_.tracker_beta * residual / dt;
  return tr.vel;
}

PlantState Ingest::process(const SensorFrame& frame) {
  ++counters_.frames;
  std::array<double, kSensorChannelCount> v{};
  // One pass without branches: a channel is bad unless min <= v <= max, which
  // a NaN fails too, and so does ±inf (the ranges are finite); which of the
  // two it was is told apart only for a rejected frame.
  std::uint32_t mask = 0;
  for (std::size_t i = 0; i < kSensorChannelCount; ++i) {
    const auto& c = params_.calibration.channels[i];
    v[i] = c.gain * frame.raw[i] + c.offset;
    const bool inside = v[i] >= params_.ranges[i].min && v[i] <= params_.ranges[i].max;
    mask |= static_cast<std::uint32_t>(!inside) << i;
  }
  // A rig without velocity sensors reports anything on those channels: not checked, not used.
  if (params_.velocity_source != VelocitySource::measured) {
    mask &= ~((1u << static_cast<unsigned>(SensorChannel::body_vel)) |
              (1u << static_cast<unsigned>(SensorChannel::wheel_vel)));
  }
  bool non_finite = false;
  bool out_of_range = false;
  if (mask != 0) [[unlikely]] {
    for (std::size_t i = 0; i < kSensorChannelCount; ++i) {
      if ((mask & (1u << i)) == 0) continue;
      if (std::isfinite(v[i])) {
        out_of_range = true;
      } else {
        non_finite = true;
      }
    }
  }
  if (have_frame_ && frame.stamp.frame_seq <= last_seq_) mask |= kRejectStale;

  if (mask != 0) {
    ++counters_.rejected_frames;
    counters_.non_finite += non_finite ? 1 : 0;
    counters_.out_of_range += out_of_range ? 1 : 0;
    counters_.stale += (mask & kRejectStale) ? 1 : 0;
    PlantState held = last_good_;
    held.stamp = frame.stamp;
    held.t_s = frame.t_s;
    held.valid = false;
    held.reject_mask = mask;
    plausibility_.note_rejected(frame.stamp.frame_seq);
    last_flags_ = {};
    return held;
  }

  have_frame_ = true;
  last_seq_ = frame.stamp.frame_seq;
  if (plausibility_.enabled()) {
    last_flags_ = plausibility_.check(last_seq_, v);
  } else if (params_.checks.detect_gaps) {
    last_flags_ = plausibility_.check_gap(last_seq_);  // the default: no per-channel work
  }
  PlantState s;
  s.stamp = frame.stamp;
  s.t_s = frame.t_s;
  s.z_s_m = v[static_cast<std::size_t>(SensorChannel::body_disp)];
  s.ddz_s_mps2 = v[static_cast<std::size_t>(SensorChannel::body_accel)];
  s.z_u_m = v[static_cast<std::size_t>(SensorChannel::wheel_disp)];
  s.ddz_u_mps2 = v[static_cast<std::size_t>(SensorChannel::wheel_accel)];
  s.f_a_n = v[static_cast<std::size_t>(SensorChannel::actuator_force)];
  s.x_sp_m = v[static_cast<std::size_t>(SensorChannel::spool_pos)];
  if (params_.velocity_source == VelocitySource::measured) {
    s.dz_s_mps = v[static_cast<std::size_t>(SensorChannel::body_vel)];
    s.dz_u_mps = v[static_cast<std::size_t>(SensorChannel::wheel_vel)];
  } else {
    s.dz_s_mps = track(body_, s.z_s_m, s.ddz_s_mps2);
    s.dz_u_mps = track(wheel_, s.z_u_m, s.ddz_u_mps2);
  }
  s.valid = true;
  s.reject_mask = 0;
  last_good_ = s;
  return s;
}

std::string Ingest::describe_rejection(std::uint32_t reject_mask) {
  std::string out;
  for (std::size_t i = 0; i < kSensorChannelCount; ++i) {
    if (reject_mask & (1u << i)) {
      if (!out.empty()) out += ", ";
      out += model::channel_name(static_cast<SensorChannel>(i));
      out += " non-finite or out of range";
    }
  }
  if (reject_mask & kRejectStale) {
    if (!out.empty()) out += ", ";
    out += "stale frame (sequence number did not advance)";
  }
  return out.empty() ? "accepted" : out;
}

}  // namespace hil::ingest
