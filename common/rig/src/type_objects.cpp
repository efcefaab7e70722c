#include <mutex>

#include "hil/rig/topic_types.h"

namespace hil::rig {

void register_type_objects() {
  static std::once_flag once;
  std::call_once(once, [] {
    // Constructing one sample of each type runs its register<Type>Types().
    [[maybe_unused]] const hil_idl::FrameStamp a;
    [[maybe_unused]] const hil_idl::SensorFrame b;
    [[maybe_unused]] const hil_idl::PlantTruth c;
    [[maybe_unused]] const hil_idl::RoadSample d;
    [[maybe_unused]] const hil_idl::PlantState e;
    [[maybe_unused]] const hil_idl::ForceDemand f;
    [[maybe_unused]] const hil_idl::ValveCommand g;
    [[maybe_unused]] const hil_idl::Gains h;
    [[maybe_unused]] const hil_idl::RigCommand i;
    [[maybe_unused]] const hil_idl::RigStatus j;
    [[maybe_unused]] const hil_idl::Health k;
    [[maybe_unused]] const hil_idl::TopicCount l;
  });
}

}  // namespace hil::rig
