#pragma once
// Sample values for the transport tests: random doubles drawn from every
// bit pattern (NaNs with payloads, infinities, denormals, signed zeros
// included) plus fixed extremes, and field-by-field bitwise comparison.

#include <gtest/gtest.h>

#include <array>
#include <bit>
#include <cstdint>
#include <limits>
#include <random>
#include <string>

#include "hil/core/signals.h"
#include "hil/transport/types.h"

namespace hil::transport::test {

class SampleMaker {
 public:
  explicit SampleMaker(std::uint64_t seed) : rng_(seed) {}

  /// Every 4th value is an extreme, the rest arbitrary bit patterns.
  double d() {
    static constexpr std::array<std::uint64_t, 12> kExtremes{
        0x0000000000000000ULL,  // +0
        0x8000000000000000ULL,  // -0
        0x7FF0000000000000ULL,  // +inf
        0xFFF0000000000000ULL,  // -inf
        0x7FF8000000000000ULL,  // quiet NaN
        0x7FF8000000000123ULL,  // quiet NaN with payload
        0xFFF80000DEADBEEFULL,  // negative NaN with payload
        0x7FF0000000000001ULL,  // signalling NaN
        0x0000000000000001ULL,  // smallest denormal
        0x000FFFFFFFFFFFFFULL,  // largest denormal
        0x7FEFFFFFFFFFFFFFULL,  // DBL_MAX
        0x0010000000000000ULL,  // DBL_MIN
    };
    const std::uint64_t r = rng_();
    if (r % 4 == 0) return std::bit_cast<double>(kExtremes[(r >> 8) % kExtremes.size()]);
    return std::bit_cast<double>(rng_());
  }
  std::uint64_t u64() {
    const std::uint64_t r = rng_();
    switch (r % 5) {
      case 0: return 0;
      case 1: return std::numeric_limits<std::uint64_t>::max();
      default: return rng_();
    }
  }
  std::int64_t i64() {
    const std::uint64_t r = rng_();
    switch (r % 5) {
      case 0: return std::numeric_limits<std::int64_t>::min();
      case 1: return std::numeric_limits<std::int64_t>::max();
      default: return static_cast<std::int64_t>(rng_());
    }
  }
  std::uint32_t u32() { return static_cast<std::uint32_t>(u64()); }
  bool b() { return (rng_() & 1U) != 0; }

  hil::FrameStamp stamp() { return {u64(), i64()}; }

  hil::SensorFrame sensor_frame() {
    hil::SensorFrame s;
    s.stamp = stamp();
    s.t_s = d();
    for (auto& v : s.raw) v = d();
    return s;
  }
  hil::PlantState plant_state() {
    hil::PlantState s;
    s.stamp = stamp();
    s.t_s = d(); s.z_s_m = d(); s.dz_s_mps = d(); s.ddz_s_mps2 = d();
    s.z_u_m = d(); s.dz_u_mps = d(); s.ddz_u_mps2 = d(); s.f_a_n = d(); s.x_sp_m = d();
    s.valid = b();
    s.reject_mask = u32();
    return s;
  }
  hil::PlantTruth plant_truth() {
    hil::PlantTruth s;
    s.stamp = stamp();
    s.t_s = d(); s.z_r_m = d(); s.dz_r_mps = d(); s.z_s_m = d(); s.dz_s_mps = d(); s.ddz_s_mps2 = d();
    s.z_u_m = d(); s.dz_u_mps = d(); s.ddz_u_mps2 = d(); s.f_a_n = d(); s.x_sp_m = d(); s.x_v_m = d();
    s.i_sv_applied_m = d(); s.tyre_load_n = d(); s.bypass_opening = d();
    s.faults_active = 0xA5A5'0000'0000'5A5AULL;
    return s;
  }
  hil::RoadSample road_sample() {
    hil::RoadSample s;
    s.stamp = stamp();
    s.t_s = d(); s.z_r_m = d(); s.dz_r_mps = d();
    return s;
  }
  hil::ForceDemand force_demand() {
    hil::ForceDemand s;
    s.stamp = stamp();
    s.f_d_n = d(); s.df_d_nps = d(); s.ddf_d_nps2 = d(); s.s = d();
    s.saturated = b();
    return s;
  }
  hil::ValveCommand valve_command() {
    hil::ValveCommand s;
    s.stamp = stamp();
    s.i_sv_m = d(); s.s_f_nps = d();
    s.limited = b(); s.bypass_cmd = d();
    return s;
  }
  hil::Gains gains() {
    hil::Gains s;
    s.gains_seq = u64();
    s.stamp = stamp();
    s.lambda1 = d(); s.lambda2 = d(); s.lambda3 = d(); s.lambda4 = d(); s.lambda5 = d();
    s.eps_force = d(); s.phi_force = d(); s.eps_valve = d(); s.phi_valve = d();
    return s;
  }

  std::string text(std::size_t max_len) {
    std::string s;
    const std::size_t n = rng_() % (max_len + 1);
    for (std::size_t i = 0; i < n; ++i) s.push_back(static_cast<char>('a' + rng_() % 26));
    return s;
  }

  hil_idl::RigCommand rig_command() {
    hil_idl::RigCommand c;
    to(c.stamp(), stamp());
    c.command_seq(u64());
    c.kind(static_cast<hil_idl::RigCommandKind>(rng_() % 7));
    c.target(text(64));
    c.argument(text(255));
    return c;
  }
  hil_idl::RigStatus rig_status() {
    hil_idl::RigStatus s;
    to(s.stamp(), stamp());
    s.process(text(64));
    s.state(static_cast<hil_idl::ProcessState>(rng_() % 6));
    s.cycle_count(u64()); s.last_command_seq(u64()); s.deadline_missed(u64());
    s.samples_lost(u64()); s.rejected_inputs(u64()); s.held_cycles(u64());
    s.detail(text(255));
    s.rig_id(u64());
    return s;
  }
  hil_idl::Health health() {
    hil_idl::Health h;
    to(h.stamp(), stamp());
    h.process(text(64));
    h.state(static_cast<hil_idl::ProcessState>(rng_() % 6));
    h.cycle_count(u64());
    for (std::size_t i = 0, n = rng_() % 17; i < n; ++i) {
      hil_idl::TopicCount t;
      t.topic(text(64));
      t.count(u64());
      h.deadline_missed_offered().push_back(t);
    }
    for (std::size_t i = 0; i < 16; ++i) {  // the bound, full
      hil_idl::TopicCount t;
      t.topic(text(64));
      t.count(u64());
      h.deadline_missed_requested().push_back(t);
    }
    h.liveliness_changes(u64()); h.samples_lost(u64()); h.rejected_inputs(u64());
    h.compute_p50_ns(i64()); h.compute_p99_ns(i64()); h.compute_max_ns(i64());
    h.cpu_percent(d());
    h.rss_bytes(u64());
    return h;
  }

 private:
  static void to(hil_idl::FrameStamp& out, const hil::FrameStamp& in) {
    out.frame_seq(in.frame_seq);
    out.frame_stamp_ns(in.frame_stamp_ns);
  }
  std::mt19937_64 rng_;
};

inline std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

#define HIL_EXPECT_BITS(a, b, field) EXPECT_EQ(bits((a).field), bits((b).field)) << #field
#define HIL_EXPECT_SAME(a, b, field) EXPECT_EQ((a).field, (b).field) << #field

inline void expect_identical(const hil::FrameStamp& a, const hil::FrameStamp& b) {
  HIL_EXPECT_SAME(a, b, frame_seq);
  HIL_EXPECT_SAME(a, b, frame_stamp_ns);
}
inline void expect_identical(const hil::SensorFrame& a, const hil::SensorFrame& b) {
  expect_identical(a.stamp, b.stamp);
  HIL_EXPECT_BITS(a, b, t_s);
  for (std::size_t i = 0; i < a.raw.size(); ++i) EXPECT_EQ(bits(a.raw[i]), bits(b.raw[i])) << "raw[" << i << "]";
}
inline void expect_identical(const hil::PlantState& a, const hil::PlantState& b) {
  expect_identical(a.stamp, b.stamp);
  HIL_EXPECT_BITS(a, b, t_s); HIL_EXPECT_BITS(a, b, z_s_m); HIL_EXPECT_BITS(a, b, dz_s_mps);
  HIL_EXPECT_BITS(a, b, ddz_s_mps2); HIL_EXPECT_BITS(a, b, z_u_m); HIL_EXPECT_BITS(a, b, dz_u_mps);
  HIL_EXPECT_BITS(a, b, ddz_u_mps2); HIL_EXPECT_BITS(a, b, f_a_n); HIL_EXPECT_BITS(a, b, x_sp_m);
  HIL_EXPECT_SAME(a, b, valid); HIL_EXPECT_SAME(a, b, reject_mask);
}
inline void expect_identical(const hil::PlantTruth& a, const hil::PlantTruth& b) {
  expect_identical(a.stamp, b.stamp);
  HIL_EXPECT_BITS(a, b, t_s); HIL_EXPECT_BITS(a, b, z_r_m); HIL_EXPECT_BITS(a, b, dz_r_mps);
  HIL_EXPECT_BITS(a, b, z_s_m); HIL_EXPECT_BITS(a, b, dz_s_mps); HIL_EXPECT_BITS(a, b, ddz_s_mps2);
  HIL_EXPECT_BITS(a, b, z_u_m); HIL_EXPECT_BITS(a, b, dz_u_mps); HIL_EXPECT_BITS(a, b, ddz_u_mps2);
  HIL_EXPECT_BITS(a, b, f_a_n); HIL_EXPECT_BITS(a, b, x_sp_m); HIL_EXPECT_BITS(a, b, x_v_m);
  HIL_EXPECT_BITS(a, b, i_sv_applied_m); HIL_EXPECT_BITS(a, b, tyre_load_n); HIL_EXPECT_BITS(a, b, bypass_opening);
  EXPECT_EQ(a.faults_active, b.faults_active);
}
inline void expect_identical(const hil::RoadSample& a, const hil::RoadSample& b) {
  expect_identical(a.stamp, b.stamp);
  HIL_EXPECT_BITS(a, b, t_s); HIL_EXPECT_BITS(a, b, z_r_m); HIL_EXPECT_BITS(a, b, dz_r_mps);
}
inline void expect_identical(const hil::ForceDemand& a, const hil::ForceDemand& b) {
  expect_identical(a.stamp, b.stamp);
  HIL_EXPECT_BITS(a, b, f_d_n); HIL_EXPECT_BITS(a, b, df_d_nps); HIL_EXPECT_BITS(a, b, ddf_d_nps2);
  HIL_EXPECT_BITS(a, b, s); HIL_EXPECT_SAME(a, b, saturated);
}
inline void expect_identical(const hil::ValveCommand& a, const hil::ValveCommand& b) {
  expect_identical(a.stamp, b.stamp);
  HIL_EXPECT_BITS(a, b, i_sv_m); HIL_EXPECT_BITS(a, b, s_f_nps); HIL_EXPECT_SAME(a, b, limited);
  HIL_EXPECT_BITS(a, b, bypass_cmd);
}
inline void expect_identical(const hil::Gains& a, const hil::Gains& b) {
  HIL_EXPECT_SAME(a, b, gains_seq);
  expect_identical(a.stamp, b.stamp);
  HIL_EXPECT_BITS(a, b, lambda1); HIL_EXPECT_BITS(a, b, lambda2); HIL_EXPECT_BITS(a, b, lambda3);
  HIL_EXPECT_BITS(a, b, lambda4); HIL_EXPECT_BITS(a, b, lambda5); HIL_EXPECT_BITS(a, b, eps_force);
  HIL_EXPECT_BITS(a, b, phi_force); HIL_EXPECT_BITS(a, b, eps_valve); HIL_EXPECT_BITS(a, b, phi_valve);
}

#undef HIL_EXPECT_BITS
#undef HIL_EXPECT_SAME

}  // namespace hil::transport::test
