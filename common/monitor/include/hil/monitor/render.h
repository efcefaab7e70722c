#pragma once
/// @file render.h
/// The terminal view of a snapshot (what `hil monitor` redraws once a
/// period): the loop's latency with a histogram, one row per topic, one row
/// per process. Plain text, at most `width` columns.

#include <string>

#include "hil/monitor/monitor.h"

namespace hil::monitor {

std::string render_text(const Json& snapshot, int width = 120);

}  // namespace hil::monitor
