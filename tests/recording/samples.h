#pragma once
// Known samples of every rig type for the recording tests: values that are
// hard to carry (NaN, ±inf, -0, denormals, the 64-bit extremes, empty and
// full strings, sequences of 0..3 elements), deterministic per index.

#include <bit>
#include <cstdint>
#include <limits>
#include <string>

#include "hil/transport/types.h"

namespace hil::recording::test {

inline double tricky(std::uint64_t i) {
  static constexpr std::uint64_t kBits[] = {
      0x0000000000000000ULL,  // +0
      0x8000000000000000ULL,  // -0
      0x7FF0000000000000ULL,  // +inf
      0xFFF0000000000000ULL,  // -inf
      0x7FF8000000000000ULL,  // NaN
      0x0000000000000001ULL,  // smallest denormal
      0x7FEFFFFFFFFFFFFFULL,  // DBL_MAX
      0x3FB999999999999AULL,  // 0.1
  };
  if (i % 3 == 0) return std::bit_cast<double>(kBits[(i / 3) % 8]);
  return static_cast<double>(i) * 1.0000000000000002 - 1e-3 * static_cast<double>(i * i) + 1.0 / 3.0;
}

inline hil_idl::FrameStamp stamp(std::uint64_t k) {
  hil_idl::FrameStamp s;
  s.frame_seq(k);
  s.frame_stamp_ns(k == 1 ? std::numeric_limits<std::int64_t>::min()
                          : static_cast<std::int64_t>(1'700'000'000'000'000'000LL + k * 1'000'003LL));
  return s;
}

inline hil_idl::SensorFrame sensor_frame(std::uint64_t k) {
  hil_idl::SensorFrame s;
  s.stamp(stamp(k));
  s.t_s(static_cast<double>(k) * 1e-3);
  for (std::size_t c = 0; c < 8; ++c) s.raw()[c] = tricky(k * 8 + c);
  return s;
}

inline hil_idl::PlantState plant_state(std::uint64_t k) {
  hil_idl::PlantState s;
  s.stamp(stamp(k));
  s.t_s(static_cast<double>(k) * 1e-3);
  s.z_s_m(tricky(k));
  s.dz_s_mps(tricky(k + 1));
  s.ddz_s_mps2(tricky(k + 2));
  s.z_u_m(tricky(k + 3));
  s.dz_u_mps(tricky(k + 4));
  s.ddz_u_mps2(tricky(k + 5));
  s.f_a_n(tricky(k + 6));
  s.x_sp_m(tricky(k + 7));
  s.valid(k % 2 == 0);
  s.reject_mask(k == 2 ? 0xFFFFFFFFu : static_cast<std::uint32_t>(k * 37));
  return s;
}

inline hil_idl::PlantTruth plant_truth(std::uint64_t k) {
  hil_idl::PlantTruth s;
  s.stamp(stamp(k));
  s.t_s(static_cast<double>(k) * 1e-3);
  s.z_r_m(tricky(k));
  s.dz_r_mps(tricky(k + 1));
  s.z_s_m(tricky(k + 2));
  s.dz_s_mps(tricky(k + 3));
  s.ddz_s_mps2(tricky(k + 4));
  s.z_u_m(tricky(k + 5));
  s.dz_u_mps(tricky(k + 6));
  s.ddz_u_mps2(tricky(k + 7));
  s.f_a_n(tricky(k + 8));
  s.x_sp_m(tricky(k + 9));
  s.x_v_m(tricky(k + 10));
  s.i_sv_applied_m(tricky(k + 11));
  s.tyre_load_n(tricky(k + 12));
  s.bypass_opening(tricky(k + 21));
  s.faults_active(k * 0x9E37'79B9'7F4A'7C15ULL);
  return s;
}

inline hil_idl::RoadSample road_sample(std::uint64_t k) {
  hil_idl::RoadSample s;
  s.stamp(stamp(k));
  s.t_s(static_cast<double>(k) * 1e-3);
  s.z_r_m(tricky(k + 13));
  s.dz_r_mps(tricky(k + 14));
  return s;
}

inline hil_idl::ForceDemand force_demand(std::uint64_t k) {
  hil_idl::ForceDemand s;
  s.stamp(stamp(k));
  s.f_d_n(tricky(k + 15));
  s.df_d_nps(tricky(k + 16));
  s.ddf_d_nps2(tricky(k + 17));
  s.s(tricky(k + 18));
  s.saturated(k % 3 == 1);
  return s;
}

inline hil_idl::ValveCommand valve_command(std::uint64_t k) {
  hil_idl::ValveCommand s;
  s.stamp(stamp(k));
  s.i_sv_m(tricky(k + 19));
  s.s_f_nps(tricky(k + 20));
  s.limited(k % 2 == 1);
  s.bypass_cmd(tricky(k + 22));
  return s;
}

inline hil_idl::Gains gains(std::uint64_t k) {
  hil_idl::Gains s;
  s.gains_seq(k == 3 ? std::numeric_limits<std::uint64_t>::max() : k);
  s.stamp(stamp(k));
  s.lambda1(25.0 + static_cast<double>(k));
  s.lambda2(10.0);
  s.lambda3(tricky(k));
  s.lambda4(1.0);
  s.lambda5(10.0);
  s.eps_force(20.0);
  s.phi_force(1.0);
  s.eps_valve(1e5);
  s.phi_valve(500.0);
  return s;
}

inline std::string text(std::uint64_t k, std::size_t max) {
  std::string s;
  const std::size_t n = (k * 7) % (max + 1);
  for (std::size_t i = 0; i < n; ++i) s.push_back(static_cast<char>('a' + (k + i) % 26));
  if (k % 4 == 1) s = std::string(max, 'Z');  // full length
  if (k % 4 == 2) s = "with \"quotes\", commas\tand\\slashes";
  return s.substr(0, max);
}

inline hil_idl::RigCommand rig_command(std::uint64_t k) {
  hil_idl::RigCommand s;
  s.stamp(stamp(k));
  s.command_seq(k);
  s.kind(static_cast<hil_idl::RigCommandKind>(k % 2 == 0 ? hil_idl::RIG_CMD_RECORD_START : hil_idl::RIG_CMD_RESUME));
  s.target("nobody_" + std::to_string(k));  // not this test's recorder
  s.argument(text(k, 256));
  return s;
}

inline hil_idl::RigStatus rig_status(std::uint64_t k) {
  hil_idl::RigStatus s;
  s.stamp(stamp(k));
  s.process(text(k, 64));
  s.state(static_cast<hil_idl::ProcessState>(k % 6));
  s.cycle_count(k * 1000);
  s.last_command_seq(k);
  s.deadline_missed(std::numeric_limits<std::uint64_t>::max() - k);
  s.samples_lost(k);
  s.rejected_inputs(k + 1);
  s.held_cycles(k + 2);
  s.detail(text(k + 3, 256));
  s.rig_id(0x5a5a000000000000ULL + k);
  return s;
}

inline hil_idl::Health health(std::uint64_t k) {
  hil_idl::Health s;
  s.stamp(stamp(k));
  s.process(text(k, 64));
  s.state(static_cast<hil_idl::ProcessState>((k + 1) % 6));
  s.cycle_count(k);
  for (std::uint64_t i = 0; i < k % 4; ++i) {
    hil_idl::TopicCount c;
    c.topic("hil/topic_" + std::to_string(i));
    c.count(i == 0 ? std::numeric_limits<std::uint64_t>::max() : i * k);
    s.deadline_missed_offered().push_back(c);
  }
  for (std::uint64_t i = 0; i < (k + 2) % 3; ++i) {
    hil_idl::TopicCount c;
    c.topic(text(k + i, 64));
    c.count(i);
    s.deadline_missed_requested().push_back(c);
  }
  s.liveliness_changes(k);
  s.samples_lost(k + 1);
  s.rejected_inputs(k + 2);
  s.compute_p50_ns(-static_cast<std::int64_t>(k));
  s.compute_p99_ns(std::numeric_limits<std::int64_t>::max());
  s.compute_max_ns(std::numeric_limits<std::int64_t>::min() + static_cast<std::int64_t>(k));
  s.cpu_percent(tricky(k));
  s.rss_bytes(k << 40);
  return s;
}

}  // namespace hil::recording::test
