// Sensor faults (issue 17) against the formulas of sensor_faults.h, computed
// here from the un-faulted frame: each kind on a channel with a non-trivial
// calibration (so "in the channel's SI unit" is checked too), the other
// channels and the times outside the window bit for bit unchanged; the
// noise's moments within their sampling bounds; spikes counted; the
// validation of overlapping and out-of-range faults by key.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "hil/model/sensor_faults.h"

namespace hil::model {
namespace {

constexpr double kDt = 1e-3;
constexpr auto kCh = SensorChannel::wheel_disp;
constexpr auto kChIndex = static_cast<std::size_t>(kCh);

SensorParams calibration() {
  SensorParams p;
  p.channels[kChIndex].gain = 2.5e-3;   // SI per raw unit
  p.channels[kChIndex].offset = -0.04;  // SI at raw 0
  p.seed = 11;
  return p;
}

double si_of(const SensorParams& cal, const SensorFrame& f) {
  return f.raw[kChIndex] * cal.channels[kChIndex].gain + cal.channels[kChIndex].offset;
}

/// A frame whose channels carry a smooth signal (raw units), sample k.
SensorFrame frame_at(std::size_t k) {
  SensorFrame f;
  f.t_s = static_cast<double>(k) * kDt;
  for (std::size_t c = 0; c < kSensorChannelCount; ++c) {
    const auto x = static_cast<double>(c);
    f.raw[c] = 10.0 * std::sin(3.0 * f.t_s + x) + x;
  }
  return f;
}

struct Trace {
  std::vector<double> clean_si, faulted_si;
};

/// n samples through `faults`, and the same frames without.
Trace run(const std::vector<SensorFault>& faults, std::size_t n) {
  const SensorParams cal = calibration();
  SensorFaults sf(faults, cal);
  Trace tr;
  for (std::size_t k = 0; k < n; ++k) {
    const SensorFrame clean = frame_at(k);
    SensorFrame f = clean;
    sf.apply(f.t_s, f);
    for (std::size_t c = 0; c < kSensorChannelCount; ++c) {
      if (c != kChIndex) {
        EXPECT_EQ(std::memcmp(&f.raw[c], &clean.raw[c], sizeof(double)), 0) << "channel " << c;
      }
    }
    tr.clean_si.push_back(si_of(cal, clean));
    tr.faulted_si.push_back(si_of(cal, f));
  }
  return tr;
}

SensorFault fault(SensorFaultKind kind, double start_s, double duration_s, double value = 0.0) {
  SensorFault f;
  f.kind = kind;
  f.channel = kCh;
  f.start_s = start_s;
  f.duration_s = duration_s;
  f.value = value;
  return f;
}

/// Sample k of the 1 kHz grid is in [start, start + duration): counted in whole samples.
bool in_window(std::size_t k, double start_s, double duration_s) {
  const auto first = static_cast<std::size_t>(std::llround(start_s / kDt));
  const auto end = static_cast<std::size_t>(std::llround((start_s + duration_s) / kDt));
  return k >= first && k < end;
}

TEST(SensorFaults, EachDeterministicKindFollowsItsFormula) {
  const double start = 0.2;
  const double dur = 0.3;
  struct Expect {
    SensorFault f;
    double (*formula)(double si, double t, double si_start);
  };
  const std::vector<Expect> cases = {
      {fault(SensorFaultKind::offset, start, dur, 0.003), [](double si, double, double) { return si + 0.003; }},
      {fault(SensorFaultKind::drift, start, dur, 0.02),
       [](double si, double t, double) { return si + 0.02 * (t - 0.2); }},
      {fault(SensorFaultKind::gain, start, dur, 0.7), [](double si, double, double) { return si * 0.7; }},
      {fault(SensorFaultKind::stuck, start, dur), [](double, double, double s0) { return s0; }},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(std::string(to_string(c.f.kind)));
    const Trace tr = run({c.f}, 800);
    const double si_start = tr.clean_si[200];
    for (std::size_t k = 0; k < tr.clean_si.size(); ++k) {
      const double t = static_cast<double>(k) * kDt;
      if (!in_window(k, start, dur)) {
        ASSERT_EQ(tr.faulted_si[k], tr.clean_si[k]) << k;  // outside: the clean value, exactly
        continue;
      }
      const double want = c.formula(tr.clean_si[k], t, si_start);
      ASSERT_NEAR(tr.faulted_si[k], want, 1e-12 * (1.0 + std::abs(want))) << k;
    }
  }
}

TEST(SensorFaults, NonFiniteIsNaNOnlyInItsWindow) {
  const Trace tr = run({fault(SensorFaultKind::non_finite, 0.1, 0.05)}, 300);
  for (std::size_t k = 0; k < tr.clean_si.size(); ++k) {
    EXPECT_EQ(std::isnan(tr.faulted_si[k]), in_window(k, 0.1, 0.05)) << k;
  }
}

TEST(SensorFaults, NoiseHasItsStandardDeviationAndNoMean) {
  const double sigma = 0.004;
  const std::size_t n = 20000;
  const Trace tr = run({fault(SensorFaultKind::noise, 0.0, 1e9, sigma)}, n);
  double sum = 0.0;
  double sum2 = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const double e = tr.faulted_si[k] - tr.clean_si[k];
    sum += e;
    sum2 += e * e;
  }
  const double mean = sum / static_cast<double>(n);
  const double var = sum2 / static_cast<double>(n) - mean * mean;
  // 5 sigma bounds: mean ~ N(0, sigma^2/n); sample variance ~ sigma^2 (1 ± sqrt(2/n)).
  EXPECT_LT(std::abs(mean), 5.0 * sigma / std::sqrt(static_cast<double>(n)));
  EXPECT_NEAR(var / (sigma * sigma), 1.0, 5.0 * std::sqrt(2.0 / static_cast<double>(n)));
}

TEST(SensorFaults, SpikesOncePerPeriodOfTheirHeight) {
  SensorFault f = fault(SensorFaultKind::spikes, 0.1, 0.45, 0.05);
  f.period_s = 0.1;
  const Trace tr = run({f}, 1000);
  std::vector<std::size_t> at;
  for (std::size_t k = 0; k < tr.clean_si.size(); ++k) {
    if (tr.faulted_si[k] == tr.clean_si[k]) continue;
    at.push_back(k);
    EXPECT_NEAR(tr.faulted_si[k] - tr.clean_si[k], 0.05, 1e-12) << k;
  }
  // Periods starting at 0.1, 0.2, 0.3, 0.4, 0.5 s (the window ends at 0.55 s): five spikes, at those samples.
  EXPECT_EQ(at, (std::vector<std::size_t>{100, 200, 300, 400, 500}));
}

TEST(SensorFaults, SameSeedSameNoiseAndResetRestarts) {
  const SensorParams cal = calibration();
  SensorFaults a({fault(SensorFaultKind::noise, 0.0, 1e9, 0.01)}, cal);
  SensorFaults b({fault(SensorFaultKind::noise, 0.0, 1e9, 0.01)}, cal);
  std::vector<double> first;
  for (std::size_t k = 0; k < 50; ++k) {
    SensorFrame fa = frame_at(k);
    SensorFrame fb = frame_at(k);
    a.apply(fa.t_s, fa);
    b.apply(fb.t_s, fb);
    ASSERT_EQ(fa.raw[kChIndex], fb.raw[kChIndex]) << k;
    first.push_back(fa.raw[kChIndex]);
  }
  a.reset();
  for (std::size_t k = 0; k < 50; ++k) {
    SensorFrame fa = frame_at(k);
    a.apply(fa.t_s, fa);
    ASSERT_EQ(fa.raw[kChIndex], first[k]) << k;
  }
  EXPECT_EQ(a.active_mask(0.5), 1U);
}

TEST(SensorFaults, ValidationNamesTheKey) {
  auto has = [](const Problems& p, const std::string& key) {
    for (const auto& e : p) {
      if (e.key == key) return true;
    }
    return false;
  };
  // A stuck fault overlapping an offset on its channel: which the sensor shows would be list order.
  std::vector<SensorFault> f = {fault(SensorFaultKind::offset, 0.0, 1.0, 0.1), fault(SensorFaultKind::stuck, 0.5, 1.0)};
  EXPECT_TRUE(has(validate_sensor_faults(f), "faults[1].kind"));
  f[1].start_s = 1.0;  // back to back: no overlap
  EXPECT_TRUE(validate_sensor_faults(f).empty());
  f[1].start_s = 0.5;
  f[1].channel = SensorChannel::body_accel;  // another channel
  EXPECT_TRUE(validate_sensor_faults(f).empty());
  // Two offsets may overlap (they add).
  EXPECT_TRUE(validate_sensor_faults({fault(SensorFaultKind::offset, 0, 1, 1), fault(SensorFaultKind::offset, 0, 1, 2)})
                  .empty());
  EXPECT_TRUE(has(validate_sensor_faults({fault(SensorFaultKind::offset, -0.1, 1.0)}), "faults[0].start_s"));
  EXPECT_TRUE(has(validate_sensor_faults({fault(SensorFaultKind::offset, 0.0, 0.0)}), "faults[0].duration_s"));
  EXPECT_TRUE(has(validate_sensor_faults({fault(SensorFaultKind::noise, 0.0, 1.0, 0.0)}), "faults[0].value"));
  EXPECT_TRUE(has(validate_sensor_faults({fault(SensorFaultKind::spikes, 0.0, 1.0, 1.0)}), "faults[0].period_s"));
  EXPECT_TRUE(has(validate_sensor_faults({fault(SensorFaultKind::gain, 0.0, 1.0, NAN)}), "faults[0].value"));
  EXPECT_THROW(SensorFaults({fault(SensorFaultKind::offset, 0.0, 0.0)}, calibration()), std::exception);
}

}  // namespace
}  // namespace hil::model
