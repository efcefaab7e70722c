#pragma once
/// @file ingest.h
/// Sensor ingest: raw frame → calibrated, validated plant state.
///
/// Inputs: SensorFrame (raw acquisition values). Output: PlantState.
/// Per channel: value = gain · raw + offset (the inverse of the sensor
/// model), then finite and range checks. A frame whose sequence number does
/// not advance is stale. A rejected frame yields valid = false with the last
/// good values held and the failing channels in reject_mask, so controllers
/// hold their outputs instead of acting on garbage.
///
/// Velocities are either the measured channels or estimated from position and
/// acceleration by a kinematic α–β tracker (ż from z and z̈), for rigs
/// without velocity sensors.
///
/// Accepted frames then pass the configured plausibility checks (rate,
/// stuck, position/velocity mismatch, gaps: plausibility.h): findings are
/// reported (last_flags, counters), the frame is still used.

#include <array>
#include <cstdint>
#include <string>

#include "hil/core/problems.h"
#include "hil/core/signals.h"
#include "hil/ingest/plausibility.h"
#include "hil/model/sensor_model.h"

namespace hil::ingest {

struct ChannelRange {
  double min = 0.0;
  double max = 0.0;
};

enum class VelocitySource : std::uint8_t { measured, estimated };

struct IngestParams {
  /// Calibration (gain, offset) per channel; noise_std is ignored here.
  model::SensorParams calibration;
  std::array<ChannelRange, kSensorChannelCount> ranges = default_ranges();
  VelocitySource velocity_source = VelocitySource::measured;
  /// α–β tracker gains for estimated velocities, 0 < alpha <= 1, 0 < beta <= 2.
  double tracker_alpha = 0.5;
  double tracker_beta = 0.2;
  double sample_period_s = 1e-3;
  /// Plausibility checks on the accepted frames (plausibility.h; off by default).
  PlausibilityParams checks;

  static std::array<ChannelRange, kSensorChannelCount> default_ranges();
  Problems validate(const std::string& prefix = "ingest") const;
};

/// Why frames were rejected (counters only grow).
struct IngestCounters {
  std::uint64_t frames = 0;
  std::uint64_t rejected_frames = 0;
  std::uint64_t non_finite = 0;
  std::uint64_t out_of_range = 0;
  std::uint64_t stale = 0;
};

/// Bit in PlantState::reject_mask for a stale (non-advancing) frame.
inline constexpr std::uint32_t kRejectStale = 1u << 31;

class Ingest {
 public:
  /// @throws ConfigError on invalid parameters.
  explicit Ingest(const IngestParams& params);

  /// Cyclic: no allocation, no logging, no throw.
  PlantState process(const SensorFrame& frame);

  void reset();
  const IngestCounters& counters() const { return counters_; }
  const IngestParams& params() const { return params_; }
  /// The plausibility checks' findings on the last accepted frame, and their counts.
  const PlausibilityFlags& last_flags() const { return last_flags_; }
  const PlausibilityCounters& plausibility_counters() const { return plausibility_.counters(); }

  /// Human-readable reason for a reject mask (off the cyclic path).
  static std::string describe_rejection(std::uint32_t reject_mask);

 private:
  struct Tracker {
    double pos = 0.0;
    double vel = 0.0;
    bool started = false;
  };
  double track(Tracker& tr, double pos, double accel) const;

  IngestParams params_;
  IngestCounters counters_;
  Plausibility plausibility_;
  PlausibilityFlags last_flags_{};
  PlantState last_good_;
  bool have_frame_ = false;
  std::uint64_t last_seq_ = 0;
  Tracker body_;
  Tracker wheel_;
};

}  // namespace hil::ingest
