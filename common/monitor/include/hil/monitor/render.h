#pragma once
/// @file render.h
/// The terminal view of a snapshot (what `hil monitor` redraws once a
/// period): the loop's latency with a histogram, one row per topic, one row
/// per process. Plain text, fixed columns (about 130 wide). The final
/// snapshot of a run (`"final": true`) shows each topic's totals over the run
/// instead of the last window's rate and latency.

#include <string>

#include "hil/monitor/monitor.h"

namespace hil::monitor {

std::string render_text(const Json& snapshot);

}  // namespace hil::monitor
