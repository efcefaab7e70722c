#pragma once
/// @file sensor_model.h
/// The plant's sensors: truth → raw acquisition values, with seeded Gaussian
/// noise and a per-channel linear calibration that ingest inverts.
///
///   raw = (value_si + n − offset) / gain,   n ~ N(0, noise_std²)
///
/// Deterministic for a given seed (same noise sequence in `hil sim` and in the
/// plant service, which keeps lockstep runs equal to the simulator).

#include <array>
#include <cstdint>
#include <random>
#include <string>

#include "hil/core/problems.h"
#include "hil/core/signals.h"

namespace hil::model {

struct ChannelCalibration {
  double gain = 1.0;       ///< SI units per raw unit, finite, != 0
  double offset = 0.0;     ///< SI units at raw 0
  double noise_std = 0.0;  ///< white noise standard deviation, SI units, >= 0
};

struct SensorParams {
  std::array<ChannelCalibration, kSensorChannelCount> channels{};
  std::uint64_t seed = 1;

  Problems validate(const std::string& prefix = "sensors") const;
};

/// Config key name of a channel (e.g. "body_accel").
const char* channel_name(SensorChannel channel);

class SensorModel {
 public:
  /// @throws ConfigError on invalid parameters.
  explicit SensorModel(const SensorParams& params);

  /// One raw frame from the truth. Advances the noise generator (8 draws)
  /// when any channel is noisy.
  SensorFrame sample(const PlantTruth& truth, const FrameStamp& stamp);

  const SensorParams& params() const { return params_; }

 private:
  SensorParams params_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> unit_normal_{0.0, 1.0};
  /// Some channel has noise_std > 0. Without noise the generator is not
  /// drawn at all (nothing depends on its sequence then).
  bool noisy_ = false;
  /// Every channel has gain 1 and offset 0: raw = value exactly ((v − 0)/1 = v).
  bool identity_ = false;
};

/// Values in SI units in SensorChannel order.
std::array<double, kSensorChannelCount> truth_channels(const PlantTruth& truth);

}  // namespace hil::model
