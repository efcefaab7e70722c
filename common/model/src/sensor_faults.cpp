#include "hil/model/sensor_faults.h"

#include <cmath>

namespace hil::model {

namespace {

constexpr std::string_view kNames[kSensorFaultKindCount] = {"stuck", "offset", "drift", "gain",
                                                            "noise", "spikes", "non_finite"};

/// The noise of the faults is a stream of its own, so adding a fault never
/// changes the sensor model's own noise sequence.
constexpr std::uint64_t kFaultSeedSalt = 0x5eed'fa17'0000'0001ULL;

bool exclusive(SensorFaultKind k) { return k == SensorFaultKind::stuck || k == SensorFaultKind::non_finite; }

bool overlap(const SensorFault& a, const SensorFault& b) {
  return fault_windows_overlap(a.start_s, a.duration_s, b.start_s, b.duration_s);
}

}  // namespace

std::string_view to_string(SensorFaultKind kind) noexcept { return kNames[static_cast<std::size_t>(kind)]; }

std::optional<SensorFaultKind> sensor_fault_kind(std::string_view name) noexcept {
  for (std::size_t i = 0; i < kSensorFaultKindCount; ++i) {
    if (kNames[i] == name) return static_cast<SensorFaultKind>(i);
  }
  return std::nullopt;
}

Problems validate_sensor_faults(const std::vector<SensorFault>& faults, const std::vector<std::string>& keys,
                                const std::string& prefix) {
  Problems p;
  auto key_of = [&](std::size_t i) { return fault_key(keys, prefix, i); };
  for (std::size_t i = 0; i < faults.size(); ++i) {
    const SensorFault& f = faults[i];
    const std::string k = key_of(i) + ".";
    validate_fault_window(p, k, f.start_s, f.duration_s);
    switch (f.kind) {
      case SensorFaultKind::offset:
      case SensorFaultKind::drift:
      case SensorFaultKind::gain:
        require(p, std::isfinite(f.value), k + "value", f.value, "must be finite");
        break;
      case SensorFaultKind::noise:
        require(p, std::isfinite(f.value) && f.value > 0.0, k + "value", f.value,
                "must be finite and > 0 (the noise's standard deviation)");
        break;
      case SensorFaultKind::spikes:
        require(p, std::isfinite(f.value), k + "value", f.value, "must be finite (the spike's height)");
        require(p, std::isfinite(f.period_s) && f.period_s >= 1e-6, k + "period_s", f.period_s,
                "must be finite and >= 1 us (one spike per period)");
        break;
      case SensorFaultKind::stuck:
      case SensorFaultKind::non_finite:
        break;
    }
    for (std::size_t j = 0; j < i; ++j) {
      const SensorFault& g = faults[j];
      if (g.channel != f.channel || !(exclusive(f.kind) || exclusive(g.kind)) || !overlap(f, g)) continue;
      p.push_back({k + "kind", std::string(to_string(f.kind)),
                   "overlaps " + key_of(j) + " (" + std::string(to_string(g.kind)) +
                       ") on channel " + channel_name(f.channel) + ": a " +
                       std::string(to_string(exclusive(f.kind) ? f.kind : g.kind)) +
                       " fault takes the channel alone"});
    }
  }
  return p;
}

SensorFaults::SensorFaults(std::vector<SensorFault> faults, const SensorParams& calibration)
    : faults_(std::move(faults)),
      calibration_(calibration),
      held_(faults_.size(), 0.0),
      latched_(faults_.size(), 0),
      spiked_(faults_.size(), -1),
      rng_(calibration.seed ^ kFaultSeedSalt) {
  throw_if_any(validate_sensor_faults(faults_), "sensor faults");
  reset();
}

void SensorFaults::reset() noexcept {
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    held_[i] = 0.0;
    latched_[i] = 0;
    spiked_[i] = -1;
  }
  rng_.seed(calibration_.seed ^ kFaultSeedSalt);
  unit_normal_.reset();
}

std::uint32_t SensorFaults::active_mask(double t_s) const noexcept {
  std::uint32_t m = 0;
  for (std::size_t i = 0; i < faults_.size() && i < 32; ++i) {
    if (faults_[i].active(t_s)) m |= 1U << i;
  }
  return m;
}

void SensorFaults::apply(double t_s, SensorFrame& frame) noexcept {
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    const SensorFault& f = faults_[i];
    if (!f.active(t_s)) continue;
    const auto c = static_cast<std::size_t>(f.channel);
    const ChannelCalibration& cal = calibration_.channels[c];
    const double si = frame.raw[c] * cal.gain + cal.offset;
    double out = si;
    switch (f.kind) {
      case SensorFaultKind::stuck:
        if (latched_[i] == 0) {
          held_[i] = si;
          latched_[i] = 1;
        }
        out = held_[i];
        break;
      case SensorFaultKind::offset: out = si + f.value; break;
      case SensorFaultKind::drift: out = si + f.value * (t_s - f.start_s); break;
      case SensorFaultKind::gain: out = si * f.value; break;
      case SensorFaultKind::noise: out = si + f.value * unit_normal_(rng_); break;
      case SensorFaultKind::spikes: {
        const auto period =
            static_cast<std::int64_t>(std::floor((t_s - f.start_s + SensorFault::kTimeTolerance_s) / f.period_s));
        if (period != spiked_[i]) {
          spiked_[i] = period;
          out = si + f.value;
        }
        break;
      }
      case SensorFaultKind::non_finite: out = std::numeric_limits<double>::quiet_NaN(); break;
    }
    // Unchanged values keep their raw bits (no round trip through the calibration).
    if (out != si || std::isnan(out)) frame.raw[c] = (out - cal.offset) / cal.gain;
  }
}

}  // namespace hil::model
