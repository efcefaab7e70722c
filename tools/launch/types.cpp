#include "types.h"

#include "hil/transport/types.h"

namespace hil::launch {

void register_types_now() {
  [[maybe_unused]] const hil_idl::FrameStamp a;
  [[maybe_unused]] const hil_idl::SensorFrame b;
  [[maybe_unused]] const hil_idl::PlantState c;
  [[maybe_unused]] const hil_idl::PlantTruth d;
  [[maybe_unused]] const hil_idl::RoadSample e;
  [[maybe_unused]] const hil_idl::ForceDemand f;
  [[maybe_unused]] const hil_idl::ValveCommand g;
  [[maybe_unused]] const hil_idl::Gains h;
  [[maybe_unused]] const hil_idl::RigCommand i;
  [[maybe_unused]] const hil_idl::RigStatus j;
  [[maybe_unused]] const hil_idl::Health k;
}

}  // namespace hil::launch
