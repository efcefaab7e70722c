#pragma once
/// @file info.h
/// What `hil bag info` prints about a session: where it came from, its time
/// span, and per topic the type, message count, rate and every kind of loss.

#include <string>

#include <nlohmann/json.hpp>

#include "hil/recording/session.h"

namespace hil::recording {

/// The summary as JSON: {"file", "finalized", "metadata": {...}, "start_ns", "end_ns",
/// "duration_s", "messages", "lost", "topics": [{"name", "type", "count", "rate_hz",
/// "first_ns", "last_ns", "writers", "lost": {"sequence_gap", "dds_sample_lost",
/// "queue_overflow"}, "paused_dropped", "received"}], "events": [...], "integrity"}.
/// @param check  run SQLite's quick_check (reads the whole file)
nlohmann::json session_info(const SessionReader& session, bool check = true);

/// The same as a table for people.
std::string format_info(const nlohmann::json& info);

}  // namespace hil::recording
