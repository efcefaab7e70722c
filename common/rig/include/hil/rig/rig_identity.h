#pragma once
/// @file rig_identity.h
/// Which launch a rig process belongs to. `hil launch` draws a random 64-bit
/// rig id per run and hands it to its children in the environment
/// (HIL_RIG_ID, 16 hex digits); every process puts it in its RigStatus. A
/// RigStatus with another non-zero id, or from a process name the rig does
/// not have, is a second rig on the domain (issue 20, case 4). 0: a process
/// started by hand, outside a launch.

#include <cstdint>
#include <string>

namespace hil::rig {

inline constexpr const char* kRigIdEnvironment = "HIL_RIG_ID";

/// A fresh non-zero id (std::random_device, mixed with time and pid).
std::uint64_t new_rig_id();
/// 16 lower-case hex digits.
std::string rig_id_text(std::uint64_t id);
/// Whether two RigStatus rig ids are of one launch: equal, or either 0 (a
/// process started by hand belongs to whichever rig it joins).
constexpr bool same_launch(std::uint64_t a, std::uint64_t b) noexcept { return a == 0 || b == 0 || a == b; }
/// HIL_RIG_ID of this process, 0 when unset. @throws ConfigError when set but not 1–16 hex digits
std::uint64_t rig_id_from_environment();

}  // namespace hil::rig
