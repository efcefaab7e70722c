#include "hil/model/sensor_model.h"

#include <cmath>

namespace hil::model {

const char* channel_name(SensorChannel channel) {
  switch (channel) {
    case SensorChannel::body_disp: return "body_disp";
    case SensorChannel::body_vel: return "body_vel";
    case SensorChannel::body_accel: return "body_accel";
    case SensorChannel::wheel_disp: return "wheel_disp";
    case SensorChannel::wheel_vel: return "wheel_vel";
    case SensorChannel::wheel_accel: return "wheel_accel";
    case SensorChannel::actuator_force: return "actuator_force";
    case SensorChannel::spool_pos: return "spool_pos";
  }
  return "?";
}

Problems SensorParams::validate(const std::string& prefix) const {
  Problems p;
  for (std::size_t i = 0; i < kSensorChannelCount; ++i) {
    const std::string key = prefix + "." + channel_name(static_cast<SensorChannel>(i));
    const ChannelCalibration& c = channels[i];
    require(p, std::isfinite(c.gain) && c.gain != 0.0, key + ".gain", c.gain, "must be finite and non-zero");
    require(p, std::isfinite(c.offset), key + ".offset", c.offset, "must be finite");
    require(p, std::isfinite(c.noise_std) && c.noise_std >= 0.0, key + ".noise_std", c.noise_std,
            "must be finite and >= 0");
  }
  return p;
}

std::array<double, kSensorChannelCount> truth_channels(const PlantTruth& t) {
  return {t.z_s_m, t.dz_s_mps, t.ddz_s_mps2, t.z_u_m, t.dz_u_mps, t.ddz_u_mps2, t.f_a_n, t.x_sp_m};
}

SensorModel::SensorModel(const SensorParams& params) : params_(params), rng_(params.seed) {
  throw_if_any(params_.validate(), "sensor parameters");
  identity_ = true;
  for (const ChannelCalibration& c : params_.channels) {
    noisy_ = noisy_ || c.noise_std > 0.0;
    identity_ = identity_ && c.gain == 1.0 && c.offset == 0.0;
  }
}

SensorFrame SensorModel::sample(const PlantTruth& truth, const FrameStamp& stamp) {
  SensorFrame frame;
  frame.stamp = stamp;
  frame.t_s = truth.t_s;
  const auto si = truth_channels(truth);
  if (!noisy_ && identity_) {
    for (std::size_t i = 0; i < kSensorChannelCount; ++i) frame.raw[i] = si[i];
    return frame;
  }
  if (!noisy_) {
    // Noiseless (the default): n = 0. The only difference to drawing and
    // scaling by 0 is the sign of an exact zero (si + (±0) vs si).
    for (std::size_t i = 0; i < kSensorChannelCount; ++i) {
      const ChannelCalibration& c = params_.channels[i];
      frame.raw[i] = (si[i] - c.offset) / c.gain;
    }
    return frame;
  }
  for (std::size_t i = 0; i < kSensorChannelCount; ++i) {
    const ChannelCalibration& c = params_.channels[i];
    // Always draw, so the noise sequence does not depend on which channels are noisy.
    const double n = unit_normal_(rng_) * c.noise_std;
    frame.raw[i] = (si[i] + n - c.offset) / c.gain;
  }
  return frame;
}

}  // namespace hil::model
