#pragma once
/// @file app.h
/// What every binary of the project shares: spdlog set-up with a level from
/// the command line, and SIGINT/SIGTERM turned into a stop flag so processes
/// shut down cleanly (DDS entities deleted, nothing left in /dev/shm).

#include <atomic>
#include <string>

namespace hil::app {

/// Configures the default spdlog logger: `name` as a prefix, level by name
/// (trace, debug, info, warn, error, off). @throws std::invalid_argument on an unknown level.
void setup_logging(const std::string& name, const std::string& level = "info");

/// Installs SIGINT/SIGTERM handlers that set the stop flag (async-signal-safe).
void install_stop_handlers();
/// True once SIGINT or SIGTERM arrived (or request_stop() was called).
bool stop_requested();
void request_stop();
/// The signal that requested the stop (0 if none).
int stop_signal();

/// The levels setup_logging accepts, for --help texts.
inline constexpr const char* kLogLevels = "trace|debug|info|warn|error|off";

}  // namespace hil::app
