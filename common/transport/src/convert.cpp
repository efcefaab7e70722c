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

// The scalar fields each pair of structs shares, by name (the IDL's accessor
// and the signal struct's member carry the same name). One list drives both
// directions, so they cannot disagree about a field.
#define HIL_PLANT_STATE_FIELDS(F) \
  F(t_s) F(z_s_m) F(dz_s_mps) F(ddz_s_mps2) F(z_u_m) F(dz_u_mps) F(ddz_u_mps2) F(f_a_n) F(x_sp_m) F(valid) F(reject_mask)
#define HIL_PLANT_TRUTH_FIELDS(F)                                                                                   \
  F(t_s) F(z_r_m) F(dz_r_mps) F(z_s_m) F(dz_s_mps) F(ddz_s_mps2) F(z_u_m) F(dz_u_mps) F(ddz_u_mps2) F(f_a_n) \
      F(x_sp_m) F(x_v_m) F(i_sv_applied_m) F(tyre_load_n) F(bypass_opening) F(faults_active)
#define HIL_ROAD_SAMPLE_FIELDS(F) F(t_s) F(z_r_m) F(dz_r_mps)
#define HIL_FORCE_DEMAND_FIELDS(F) F(f_d_n) F(df_d_nps) F(ddf_d_nps2) F(s) F(saturated)
#define HIL_VALVE_COMMAND_FIELDS(F) F(i_sv_m) F(s_f_nps) F(limited) F(bypass_cmd)
#define HIL_GAINS_FIELDS(F) \
  F(gains_seq) F(lambda1) F(lambda2) F(lambda3) F(lambda4) F(lambda5) F(eps_force) F(phi_force) F(eps_valve) F(phi_valve)

#define HIL_FIELD_TO_IDL(name) out.name(in.name);
#define HIL_FIELD_FROM_IDL(name) out.name = in.name();

/// to_idl / from_idl of a stamped type from its field list.
#define HIL_STAMPED_CONVERSIONS(Type, FIELDS)                                 \
  void to_idl(const hil::Type& in, hil_idl::Type& out) noexcept {             \
    to_idl(in.stamp, out.stamp());                                            \
    FIELDS(HIL_FIELD_TO_IDL)                                                  \
  }                                                                           \
  void from_idl(const hil_idl::Type& in, hil::Type& out) noexcept {           \
    from_idl(in.stamp(), out.stamp);                                          \
    FIELDS(HIL_FIELD_FROM_IDL)                                                \
  }

HIL_STAMPED_CONVERSIONS(PlantState, HIL_PLANT_STATE_FIELDS)
HIL_STAMPED_CONVERSIONS(PlantTruth, HIL_PLANT_TRUTH_FIELDS)
HIL_STAMPED_CONVERSIONS(RoadSample, HIL_ROAD_SAMPLE_FIELDS)
HIL_STAMPED_CONVERSIONS(ForceDemand, HIL_FORCE_DEMAND_FIELDS)
HIL_STAMPED_CONVERSIONS(ValveCommand, HIL_VALVE_COMMAND_FIELDS)
HIL_STAMPED_CONVERSIONS(Gains, HIL_GAINS_FIELDS)

}  // namespace hil::transport
