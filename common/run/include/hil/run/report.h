#pragma once
/// @file report.h
/// The run summary a person reads (a table) and a program reads (JSON),
/// shared by `hil sim`, `hil launch` and `hil bag export`.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "hil/metrics/ride_metrics.h"
#include "hil/model/plant_params.h"

namespace hil::run {

struct LabelledSummary {
  std::string label;  ///< e.g. "paper_road1 / fixed"
  metrics::RideSummary summary;
};

/// A fixed-width table, one column per run, one row per metric with its unit.
std::string format_metrics_table(const std::vector<LabelledSummary>& runs);

/// {"label": ..., "metrics": {"rms_body_accel_mps2": {"value": .., "unit": ".."}, ...}, ...extra}
nlohmann::json metrics_json(const LabelledSummary& run);

/// The valve and bypass as a person reads them, e.g. "valve 38.0 L/min at 70 bar
/// (stroke 7.01 mm, no-load piston speed 2.34 m/s); bypass 60 L/min at 5 bar, blow-off at 83 bar".
std::string describe_valve(const model::PlantParams& plant);
/// The same for the run metadata: {"rated_flow_lpm_at_70bar", "stroke_m", "no_load_piston_speed_mps", "bypass": {...}}.
nlohmann::json valve_json(const model::PlantParams& plant);

/// Writes JSON to a file. @throws std::runtime_error naming the path on failure.
void write_json_file(const std::string& path, const nlohmann::json& j);

}  // namespace hil::run
