#include "hil/sim/report.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <stdexcept>

namespace hil::sim {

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

void write_json_file(const std::string& path, const nlohmann::json& j) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot open for writing: " + std::strerror(errno));
  out << j.dump(2) << "\n";
  out.flush();
  if (!out) throw std::runtime_error(path + ": write failed (disk full?)");
}

}  // namespace hil::sim
