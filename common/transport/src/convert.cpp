#include "hil/transport/convert.h"

#include <cstddef>
#include <tuple>
#include <type_traits>

namespace hil::transport {

// Every field copied as is: a double assignment preserves its bits (NaN
// payloads included) on IEEE 754 hardware; nothing is computed.

void to_idl(const hil::FrameStamp& in, hil_idl::FrameStamp& out) noexcept {
  out.frame_seq(in.frame_seq);
  out.frame_stamp_ns(in.frame_stamp_ns);
}
void from_idl(const hil_idl::FrameStamp& in, hil::FrameStamp& out) noexcept {
  out.frame_seq = in.frame_seq();
  out.frame_stamp_ns = in.frame_stamp_ns();
}

void to_idl(const hil::SensorFrame& in, hil_idl::SensorFrame& out) noexcept {
  to_idl(in.stamp, out.stamp());
  out.t_s(in.t_s);
  static_assert(std::tuple_size_v<std::decay_t<decltype(out.raw())>> == hil::kSensorChannelCount);
  for (std::size_t i = 0; i < hil::kSensorChannelCount; ++i) out.raw()[i] = in.raw[i];
}
void from_idl(const hil_idl::SensorFrame& in, hil::SensorFrame& out) noexcept {
  from_idl(in.stamp(), out.stamp);
  out.t_s = in.t_s();
  for (std::size_t i = 0; i < hil::kSensorChannelCount; ++i) out.raw[i] = in.raw()[i];
}

void to_idl(const hil::PlantState& in, hil_idl::PlantState& out) noexcept {
  to_idl(in.stamp, out.stamp());
  out.t_s(in.t_s);
  out.z_s_m(in.z_s_m);
  out.dz_s_mps(in.dz_s_mps);
  out.ddz_s_mps2(in.ddz_s_mps2);
  out.z_u_m(in.z_u_m);
  out.dz_u_mps(in.dz_u_mps);
  out.ddz_u_mps2(in.ddz_u_mps2);
  out.f_a_n(in.f_a_n);
  out.x_sp_m(in.x_sp_m);
  out.valid(in.valid);
  out.reject_mask(in.reject_mask);
}
void from_idl(const hil_idl::PlantState& in, hil::PlantState& out) noexcept {
  from_idl(in.stamp(), out.stamp);
  out.t_s = in.t_s();
  out.z_s_m = in.z_s_m();
  out.dz_s_mps = in.dz_s_mps();
  out.ddz_s_mps2 = in.ddz_s_mps2();
  out.z_u_m = in.z_u_m();
  out.dz_u_mps = in.dz_u_mps();
  out.ddz_u_mps2 = in.ddz_u_mps2();
  out.f_a_n = in.f_a_n();
  out.x_sp_m = in.x_sp_m();
  out.valid = in.valid();
  out.reject_mask = in.reject_mask();
}

void to_idl(const hil::PlantTruth& in, hil_idl::PlantTruth& out) noexcept {
  to_idl(in.stamp, out.stamp());
  out.t_s(in.t_s);
  out.z_r_m(in.z_r_m);
  out.dz_r_mps(in.dz_r_mps);
  out.z_s_m(in.z_s_m);
  out.dz_s_mps(in.dz_s_mps);
  out.ddz_s_mps2(in.ddz_s_mps2);
  out.z_u_m(in.z_u_m);
  out.dz_u_mps(in.dz_u_mps);
  out.ddz_u_mps2(in.ddz_u_mps2);
  out.f_a_n(in.f_a_n);
  out.x_sp_m(in.x_sp_m);
  out.x_v_m(in.x_v_m);
  out.i_sv_applied_m(in.i_sv_applied_m);
  out.tyre_load_n(in.tyre_load_n);
}
void from_idl(const hil_idl::PlantTruth& in, hil::PlantTruth& out) noexcept {
  from_idl(in.stamp(), out.stamp);
  out.t_s = in.t_s();
  out.z_r_m = in.z_r_m();
  out.dz_r_mps = in.dz_r_mps();
  out.z_s_m = in.z_s_m();
  out.dz_s_mps = in.dz_s_mps();
  out.ddz_s_mps2 = in.ddz_s_mps2();
  out.z_u_m = in.z_u_m();
  out.dz_u_mps = in.dz_u_mps();
  out.ddz_u_mps2 = in.ddz_u_mps2();
  out.f_a_n = in.f_a_n();
  out.x_sp_m = in.x_sp_m();
  out.x_v_m = in.x_v_m();
  out.i_sv_applied_m = in.i_sv_applied_m();
  out.tyre_load_n = in.tyre_load_n();
}

void to_idl(const hil::RoadSample& in, hil_idl::RoadSample& out) noexcept {
  to_idl(in.stamp, out.stamp());
  out.t_s(in.t_s);
  out.z_r_m(in.z_r_m);
  out.dz_r_mps(in.dz_r_mps);
}
void from_idl(const hil_idl::RoadSample& in, hil::RoadSample& out) noexcept {
  from_idl(in.stamp(), out.stamp);
  out.t_s = in.t_s();
  out.z_r_m = in.z_r_m();
  out.dz_r_mps = in.dz_r_mps();
}

void to_idl(const hil::ForceDemand& in, hil_idl::ForceDemand& out) noexcept {
  to_idl(in.stamp, out.stamp());
  out.f_d_n(in.f_d_n);
  out.df_d_nps(in.df_d_nps);
  out.ddf_d_nps2(in.ddf_d_nps2);
  out.s(in.s);
  out.saturated(in.saturated);
}
void from_idl(const hil_idl::ForceDemand& in, hil::ForceDemand& out) noexcept {
  from_idl(in.stamp(), out.stamp);
  out.f_d_n = in.f_d_n();
  out.df_d_nps = in.df_d_nps();
  out.ddf_d_nps2 = in.ddf_d_nps2();
  out.s = in.s();
  out.saturated = in.saturated();
}

void to_idl(const hil::ValveCommand& in, hil_idl::ValveCommand& out) noexcept {
  to_idl(in.stamp, out.stamp());
  out.i_sv_m(in.i_sv_m);
  out.s_f_nps(in.s_f_nps);
  out.limited(in.limited);
}
void from_idl(const hil_idl::ValveCommand& in, hil::ValveCommand& out) noexcept {
  from_idl(in.stamp(), out.stamp);
  out.i_sv_m = in.i_sv_m();
  out.s_f_nps = in.s_f_nps();
  out.limited = in.limited();
}

void to_idl(const hil::Gains& in, hil_idl::Gains& out) noexcept {
  out.gains_seq(in.gains_seq);
  to_idl(in.stamp, out.stamp());
  out.lambda1(in.lambda1);
  out.lambda2(in.lambda2);
  out.lambda3(in.lambda3);
  out.lambda4(in.lambda4);
  out.lambda5(in.lambda5);
  out.eps_force(in.eps_force);
  out.phi_force(in.phi_force);
  out.eps_valve(in.eps_valve);
  out.phi_valve(in.phi_valve);
}
void from_idl(const hil_idl::Gains& in, hil::Gains& out) noexcept {
  out.gains_seq = in.gains_seq();
  from_idl(in.stamp(), out.stamp);
  out.lambda1 = in.lambda1();
  out.lambda2 = in.lambda2();
  out.lambda3 = in.lambda3();
  out.lambda4 = in.lambda4();
  out.lambda5 = in.lambda5();
  out.eps_force = in.eps_force();
  out.phi_force = in.phi_force();
  out.eps_valve = in.eps_valve();
  out.phi_valve = in.phi_valve();
}

}  // namespace hil::transport
