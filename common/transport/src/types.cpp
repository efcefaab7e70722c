#include "hil/transport/types.h"

#include <mutex>

namespace hil::transport {

void register_rig_type_objects() {
  static std::once_flag once;
  std::call_once(once, [] {
    // The generated constructors call register<Type>Types(), each its
    // dependencies first (FrameStamp, ProcessState, TopicCount ...).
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

std::string_view to_string(hil_idl::ProcessState state) noexcept {
  switch (state) {
    case hil_idl::PROCESS_STARTING:
      return "starting";
    case hil_idl::PROCESS_RUNNING:
      return "running";
    case hil_idl::PROCESS_PAUSED:
      return "paused";
    case hil_idl::PROCESS_DEGRADED:
      return "degraded";
    case hil_idl::PROCESS_SAFE_STATE:
      return "safe_state";
    case hil_idl::PROCESS_STOPPED:
      return "stopped";
  }
  return "?";
}

std::string_view to_string(hil_idl::RigCommandKind kind) noexcept {
  switch (kind) {
    case hil_idl::RIG_CMD_START:
      return "start";
    case hil_idl::RIG_CMD_STOP:
      return "stop";
    case hil_idl::RIG_CMD_PAUSE:
      return "pause";
    case hil_idl::RIG_CMD_RESUME:
      return "resume";
    case hil_idl::RIG_CMD_RECORD_START:
      return "record_start";
    case hil_idl::RIG_CMD_RECORD_STOP:
      return "record_stop";
    case hil_idl::RIG_CMD_SHUTDOWN:
      return "shutdown";
  }
  return "?";
}

}  // namespace hil::transport
