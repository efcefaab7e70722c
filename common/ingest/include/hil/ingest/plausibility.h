#pragma once
/// @file plausibility.h
/// Plausibility checks a rig engineer configures on the calibrated sensor
/// channels (issue 17, detection): what a range check cannot see, a sensor
/// that reads a believable value that is wrong. Per frame k, per channel c
/// (value v_k in the channel's SI unit, sample period dt):
///
///   rate      |v_k − v_j| / ((k − j) dt) > max_rate[c], j the last frame checked
///                                                              (a jump: spike, wiring)
///   stuck     v_k stays within ±stuck_band[c] of the first of a run of
///             stuck_samples[c] consecutive frames (a gap starts a new run)
///                                                              (a frozen sensor)
///   mismatch  position vs velocity of the body (z_s, ż_s) and of the wheel
///             (z_u, ż_u): |(z_k − z_{k−1})/dt − (ż_k + ż_{k−1})/2| > velocity_mismatch_mps
///             for mismatch_samples consecutive frames        (one of the pair is wrong;
///             the trapezoid is exact for a velocity linear in time)
///   gap       frame_seq advanced by more than 1 past the last frame seen,
///             checked or rejected (frames lost on the way)
///
/// A stuck channel is flagged from the stuck_samples-th sample of the run
/// on, so a sensor that freezes at frame j is flagged at frame
/// j + stuck_samples − 1 at the latest. Every check but the gap's is off
/// until configured (0); thresholds are per channel, in its unit. Detection only: what is done
/// about a flag is the reaction's (the alarms). Real-time safe: no
/// allocation, no logging, no throw.

#include <array>
#include <cstdint>
#include <string>

#include "hil/core/problems.h"
#include "hil/core/signals.h"

namespace hil::ingest {

/// Reason codes of the checks (Health::detected_by_check, idl/Health.idl).
enum class PlausibilityCheck : std::uint8_t { none = 0, rate = 1, stuck = 2, mismatch = 3, gap = 4 };
inline constexpr std::size_t kPlausibilityCheckCount = 5;
/// A stable identifier ("stuck"), for JSON keys and logs.
const char* key_of(PlausibilityCheck c) noexcept;

struct ChannelChecks {
  double max_rate = 0.0;            ///< [unit/s], > 0; 0: off
  double stuck_band = 0.0;          ///< [unit], >= 0 (0: no change at all)
  std::uint32_t stuck_samples = 0;  ///< >= 2; 0: off
};

struct PlausibilityParams {
  std::array<ChannelChecks, kSensorChannelCount> channels{};
  double velocity_mismatch_mps = 0.0;  ///< > 0; 0: off
  std::uint32_t mismatch_samples = 1;  ///< >= 1
  bool detect_gaps = true;

  Problems validate(const std::string& prefix = "ingest.checks") const;
};

/// One frame's findings: bit c of a mask is channel c (SensorChannel).
struct PlausibilityFlags {
  std::uint32_t rate = 0;
  std::uint32_t stuck = 0;
  std::uint32_t mismatch = 0;  ///< the pair's channels: both positions and velocities of body or wheel
  std::uint64_t frames_missing = 0;  ///< gap: frames skipped before this one
  bool any() const noexcept { return (rate | stuck | mismatch) != 0 || frames_missing != 0; }
};

/// Counts of frames with each finding, and of onsets (a flag that was clear
/// the frame before) per channel, for Health and the ingest's log.
struct PlausibilityCounters {
  std::uint64_t rate_frames = 0, stuck_frames = 0, mismatch_frames = 0, gaps = 0, frames_missing = 0;
  std::array<std::uint64_t, kSensorChannelCount> stuck_onsets{};
  std::array<std::uint64_t, kSensorChannelCount> rate_onsets{};
  std::uint64_t mismatch_onsets = 0;

  /// Frames with each finding, by reason code (element 0 unused): what Health carries.
  std::array<std::uint64_t, kPlausibilityCheckCount> frames_by_check() const noexcept {
    return {0, rate_frames, stuck_frames, mismatch_frames, gaps};
  }
};

/// The reason of a frame's findings, the most telling first (stuck, mismatch, rate, gap); none if clear.
PlausibilityCheck main_finding(const PlausibilityFlags& f) noexcept;

/// "body_accel stuck (1 onset), 3 frame gaps (7 frames missing)": what
/// `now` found beyond `before` (empty: nothing new). Allocates: for reports.
std::string describe_new_findings(const PlausibilityCounters& now, const PlausibilityCounters& before);

class Plausibility {
 public:
  /// @param sample_period_s  dt of the rate and mismatch checks (> 0)
  /// @throws ConfigError on invalid parameters
  Plausibility(const PlausibilityParams& params, double sample_period_s);

  /// Checks frame `seq` with calibrated values `v` (all finite: the caller's
  /// range check comes first; a rejected frame is not passed in).
  PlausibilityFlags check(std::uint64_t seq, const std::array<double, kSensorChannelCount>& v) noexcept;
  /// Frame `seq` arrived and was rejected: seen (no gap), not a sample (the
  /// frames around it are not consecutive for the rate, stuck and mismatch runs).
  void note_rejected(std::uint64_t seq) noexcept;
  /// Only the gap check, for frame `seq` (what check() does with every other
  /// check off, without its per-channel work: the default configuration).
  PlausibilityFlags check_gap(std::uint64_t seq) noexcept;
  void reset() noexcept;
  const PlausibilityCounters& counters() const noexcept { return counters_; }
  const PlausibilityParams& params() const noexcept { return params_; }
  bool enabled() const noexcept { return enabled_; }

 private:
  PlausibilityParams params_;
  double dt_;
  bool enabled_;
  bool have_prev_ = false;
  std::uint64_t prev_seq_ = 0;  ///< the last frame checked
  bool have_seen_ = false;
  std::uint64_t last_seen_seq_ = 0;  ///< the last frame checked or rejected
  std::array<double, kSensorChannelCount> prev_{};
  std::array<double, kSensorChannelCount> stuck_ref_{};
  std::array<std::uint32_t, kSensorChannelCount> stuck_run_{};
  std::uint32_t mismatch_run_[2] = {0, 0};  ///< body, wheel
  PlausibilityFlags last_{};
  PlausibilityCounters counters_{};
};

}  // namespace hil::ingest
