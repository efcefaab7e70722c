#pragma once
/// @file convert.h
/// Exact conversions between the plain signal structs of hil/core/signals.h
/// and the IDL types (hil_idl::*), both directions. Every field is copied
/// as is: doubles bit for bit (NaN payloads, signed zeros, infinities,
/// denormals included), integers and flags unchanged.
///
/// The out-parameter forms are the real-time path (no allocation, noexcept);
/// the value forms are for convenience.

#include "hil/core/signals.h"
#include "hil/transport/types.h"

namespace hil::transport {

void to_idl(const hil::FrameStamp& in, hil_idl::FrameStamp& out) noexcept;
void to_idl(const hil::SensorFrame& in, hil_idl::SensorFrame& out) noexcept;
void to_idl(const hil::PlantState& in, hil_idl::PlantState& out) noexcept;
void to_idl(const hil::PlantTruth& in, hil_idl::PlantTruth& out) noexcept;
void to_idl(const hil::RoadSample& in, hil_idl::RoadSample& out) noexcept;
void to_idl(const hil::ForceDemand& in, hil_idl::ForceDemand& out) noexcept;
void to_idl(const hil::ValveCommand& in, hil_idl::ValveCommand& out) noexcept;
void to_idl(const hil::Gains& in, hil_idl::Gains& out) noexcept;

void from_idl(const hil_idl::FrameStamp& in, hil::FrameStamp& out) noexcept;
void from_idl(const hil_idl::SensorFrame& in, hil::SensorFrame& out) noexcept;
void from_idl(const hil_idl::PlantState& in, hil::PlantState& out) noexcept;
void from_idl(const hil_idl::PlantTruth& in, hil::PlantTruth& out) noexcept;
void from_idl(const hil_idl::RoadSample& in, hil::RoadSample& out) noexcept;
void from_idl(const hil_idl::ForceDemand& in, hil::ForceDemand& out) noexcept;
void from_idl(const hil_idl::ValveCommand& in, hil::ValveCommand& out) noexcept;
void from_idl(const hil_idl::Gains& in, hil::Gains& out) noexcept;

/// The IDL type of a signal struct and back: IdlOf<hil::PlantState> is
/// hil_idl::PlantState, SignalOf<hil_idl::PlantState> is hil::PlantState.
template <class Signal>
struct IdlTypeOf;
template <class Idl>
struct SignalTypeOf;

#define HIL_TRANSPORT_PAIR(Name)                     \
  template <>                                        \
  struct IdlTypeOf<hil::Name> {                      \
    using type = hil_idl::Name;                      \
  };                                                 \
  template <>                                        \
  struct SignalTypeOf<hil_idl::Name> {               \
    using type = hil::Name;                          \
  };
HIL_TRANSPORT_PAIR(FrameStamp)
HIL_TRANSPORT_PAIR(SensorFrame)
HIL_TRANSPORT_PAIR(PlantState)
HIL_TRANSPORT_PAIR(PlantTruth)
HIL_TRANSPORT_PAIR(RoadSample)
HIL_TRANSPORT_PAIR(ForceDemand)
HIL_TRANSPORT_PAIR(ValveCommand)
HIL_TRANSPORT_PAIR(Gains)
#undef HIL_TRANSPORT_PAIR

template <class Signal>
using IdlOf = typename IdlTypeOf<Signal>::type;
template <class Idl>
using SignalOf = typename SignalTypeOf<Idl>::type;

template <class Signal>
IdlOf<Signal> to_idl(const Signal& in) {
  IdlOf<Signal> out;
  to_idl(in, out);
  return out;
}

template <class Idl>
SignalOf<Idl> from_idl(const Idl& in) {
  SignalOf<Idl> out;
  from_idl(in, out);
  return out;
}

}  // namespace hil::transport
