#include "hil/run/report.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <stdexcept>

namespace hil::run {

std::string format_metrics_table(const std::vector<LabelledSummary>& runs) {
  if (runs.empty()) return "";
  const auto first = metrics::metric_entries(runs.front().summary);
  std::size_t name_w = 6;
  for (const auto& e : first) name_w = std::max(name_w, e.name.size() + e.unit.size() + 3);
  std::size_t col_w = 12;
  for (const auto& r : runs) col_w = std::max(col_w, r.label.size() + 2);
  std::string out;
  char buf[256];
  std::snprintf(buf, sizeof buf, "%-*s", static_cast<int>(name_w), "metric");
  out += buf;
  for (const auto& r : runs) {
    std::snprintf(buf, sizeof buf, "%*s", static_cast<int>(col_w), r.label.c_str());
    out += buf;
  }
  out += "\n";
  for (std::size_t i = 0; i < first.size(); ++i) {
    const std::string name = first[i].name + " [" + first[i].unit + "]";
    std::snprintf(buf, sizeof buf, "%-*s", static_cast<int>(name_w), name.c_str());
    out += buf;
    for (const auto& r : runs) {
      const auto entries = metrics::metric_entries(r.summary);
      double v = 0.0;
      bool found = false;
      for (const auto& e : entries) {
        if (e.name == first[i].name) {
          v = e.value;
          found = true;
        }
      }
      if (found) {
        std::snprintf(buf, sizeof buf, "%*.5g", static_cast<int>(col_w), v);
      } else {
        std::snprintf(buf, sizeof buf, "%*s", static_cast<int>(col_w), "-");
      }
      out += buf;
    }
    out += "\n";
  }
  return out;
}

nlohmann::json metrics_json(const LabelledSummary& run) {
  nlohmann::json m = nlohmann::json::object();
  for (const auto& e : metrics::metric_entries(run.summary)) {
    m[e.name] = {{"value", e.value}, {"unit", e.unit}};
  }
  return {{"label", run.label}, {"metrics", m}};
}

std::string describe_valve(const model::PlantParams& plant) {
  const model::ActuatorParams& a = plant.actuator;
  const model::BypassParams& b = plant.bypass;
  char buf[320];
  std::snprintf(buf, sizeof buf, "valve %.1f L/min at 70 bar (stroke %.2f mm, no-load piston speed %.2f m/s)",
                a.rated_flow_lpm(70.0), a.spool_stroke_m * 1e3, a.no_load_piston_speed_mps());
  std::string out = buf;
  if (!b.enabled) return out + "; no bypass";
  std::snprintf(buf, sizeof buf, "; bypass %.0f L/min at %.0f bar (%.0f ms)", b.rated_flow_lpm, b.rated_drop_bar,
                b.time_constant_s * 1e3);
  out += buf;
  if (b.blow_off) {
    std::snprintf(buf, sizeof buf, ", blow-off at %.0f bar", b.crack_ratio * a.P_s_pa * 1e-5);
    out += buf;
  }
  return out;
}

nlohmann::json valve_json(const model::PlantParams& plant) {
  const model::ActuatorParams& a = plant.actuator;
  const model::BypassParams& b = plant.bypass;
  nlohmann::json j = {{"rated_flow_lpm_at_70bar", a.rated_flow_lpm(70.0)},
                      {"stroke_m", a.spool_stroke_m},
                      {"no_load_piston_speed_mps", a.no_load_piston_speed_mps()}};
  j["bypass"] = {{"enabled", b.enabled},
                 {"rated_flow_lpm", b.rated_flow_lpm},
                 {"rated_drop_bar", b.rated_drop_bar},
                 {"time_constant_s", b.time_constant_s},
                 {"blow_off", b.blow_off},
                 {"crack_pressure_pa", b.crack_ratio * a.P_s_pa}};
  return j;
}

void write_json_file(const std::string& path, const nlohmann::json& j) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot open for writing: " + std::strerror(errno));
  out << j.dump(2) << "\n";
  out.flush();
  if (!out) throw std::runtime_error(path + ": write failed (disk full?)");
}

}  // namespace hil::run
