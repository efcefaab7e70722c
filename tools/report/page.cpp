#include "page.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <sstream>
#include <stdexcept>

namespace hil::report {
namespace {

constexpr const char* kMarker = "<!-- hil-report columns:";
constexpr const char* kNoValue = "–";

struct MetricText {
  const char* name;
  const char* header;  ///< without unit
  const char* unit;    ///< "" = dimensionless
  const char* explanation;
};

constexpr MetricText kMetricTexts[] = {
    {"rms_body_accel_mps2", "RMS z̈_s", "m/s²", "root mean square of the body acceleration over the run"},
    {"peak_body_accel_mps2", "peak z̈_s", "m/s²", "largest absolute body acceleration"},
    {"rms_wk_body_accel_mps2", "RMS Wk z̈_s", "m/s²",
     "RMS of the body acceleration weighted by ISO 2631-1 Wk (vertical comfort); the filter starts at rest, "
     "nothing is discarded"},
    {"rms_z_s_m", "RMS z_s", "m", "root mean square of the body displacement"},
    {"peak_z_s_m", "peak z_s", "m", "largest absolute body displacement"},
    {"max_susp_travel_m", "max travel", "m", "largest absolute suspension travel z_s − z_u"},
    {"peak_tyre_load_ratio", "peak tyre load ratio", "",
     "largest dynamic tyre force over the static wheel load; above 1 the wheel leaves the road"},
    {"peak_f_a_n", "peak f_a", "N", "largest absolute actuator force"},
    {"chattering_index", "chattering index", "",
     "share of the valve command's AC power above 25 Hz (0 smooth, ~1 switching every few steps)"},
    {"time_at_force_limit_s", "time at force limit", "s", "time with |f_a| at 99 % or more of P_s·A_p"},
    {"duration_s", "duration", "s", "simulated time"},
    {"samples", "samples", "", "control steps"},
};

const MetricText* text_of(const std::string& metric) {
  for (const auto& t : kMetricTexts) {
    if (metric == t.name) return &t;
  }
  return nullptr;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> split_row(const std::string& line) {
  std::string s = trim(line);
  if (s.starts_with("|")) s.erase(0, 1);
  if (s.ends_with("|")) s.pop_back();
  std::vector<std::string> cells;
  std::string cur;
  for (char c : s) {
    if (c == '|') {
      cells.push_back(trim(cur));
      cur.clear();
    } else {
      cur += c;
    }
  }
  cells.push_back(trim(cur));
  return cells;
}

std::optional<double> parse_number(const std::string& text) {
  if (text.empty()) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size()) return std::nullopt;
  return v;
}

std::string row_name(const std::vector<std::string>& cells) {
  return cells.size() >= 2 ? cells[0] + " / " + cells[1] : (cells.empty() ? "" : cells[0]);
}

}  // namespace

std::string format_number(double v, int digits) {
  if (std::isnan(v)) return "NaN";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (v == 0.0) return "0";
  digits = std::clamp(digits, 1, 17);
  char buf[64];
  // Round first, so 9.9996 at 4 digits is judged by its rounded value 10.00.
  std::snprintf(buf, sizeof buf, "%.*e", digits - 1, v);
  const double rounded = std::strtod(buf, nullptr);
  const int e = static_cast<int>(std::floor(std::log10(std::fabs(rounded))));
  if (e < -3 || e >= 6) return buf;
  std::snprintf(buf, sizeof buf, "%.*f", std::max(0, digits - 1 - e), v);
  return buf;
}

double half_unit(const std::string& text) {
  const auto epos = text.find_first_of("eE");
  const std::string mantissa = text.substr(0, epos);
  int exponent = 0;
  if (epos != std::string::npos) exponent = std::atoi(text.c_str() + epos + 1);
  const auto dot = mantissa.find('.');
  const int decimals = dot == std::string::npos ? 0 : static_cast<int>(mantissa.size() - dot - 1);
  return 0.5 * std::pow(10.0, exponent - decimals);
}

std::string metric_header(const std::string& metric) {
  const MetricText* t = text_of(metric);
  if (!t) return metric;
  return std::string(t->header) + (t->unit[0] ? std::string(" [") + t->unit + "]" : "");
}

std::string metric_short_header(const std::string& metric) {
  const MetricText* t = text_of(metric);
  return t ? t->header : metric;
}

std::string metric_explanation(const std::string& metric) {
  const MetricText* t = text_of(metric);
  return t ? t->explanation : "";
}

PageTable build_table(const Table& table, const SummaryOf& summary, int digits) {
  PageTable pt;
  pt.title = table.title;
  pt.keys = {"road", "controller"};
  pt.headers = {"Road", "Controller"};
  for (const auto& m : table.metrics) {
    pt.keys.push_back(m);
    pt.headers.push_back(metric_header(m));
  }
  for (const auto& m : table.ratios) {
    pt.keys.push_back("ratio:" + m);
    pt.headers.push_back(metric_short_header(m) + " / " + table.reference);
  }
  std::size_t ref = table.columns.size();
  for (std::size_t c = 0; c < table.columns.size(); ++c) {
    if (table.columns[c].label == table.reference) ref = c;
  }
  auto value_of = [](const metrics::RideSummary& s, const std::string& name) -> std::optional<double> {
    for (const auto& e : metrics::metric_entries(s)) {
      if (e.name == name) return e.value;
    }
    return std::nullopt;
  };
  for (std::size_t r = 0; r < table.roads.size(); ++r) {
    for (std::size_t c = 0; c < table.columns.size(); ++c) {
      if (!table.roads[r].shows(table.columns[c].label)) continue;
      std::vector<Cell> row = {{table.roads[r].label, std::nullopt}, {table.columns[c].label, std::nullopt}};
      const auto& s = summary(r, c);
      for (const auto& m : table.metrics) {
        const auto v = value_of(s, m);
        if (v && std::isfinite(*v)) {
          row.push_back({format_number(*v, digits), *v});
        } else {
          row.push_back({v ? format_number(*v, digits) : kNoValue, std::nullopt});
        }
      }
      for (const auto& m : table.ratios) {
        const auto v = value_of(s, m);
        const auto base = ref < table.columns.size() ? value_of(summary(r, ref), m) : std::nullopt;
        if (v && base && *base != 0.0 && std::isfinite(*v / *base)) {
          const double q = *v / *base;
          row.push_back({format_number(q, 3), q});
        } else {
          row.push_back({kNoValue, std::nullopt});
        }
      }
      pt.rows.push_back(std::move(row));
    }
  }
  return pt;
}

std::string render_page(const std::string& header, const std::vector<PageTable>& tables) {
  std::string out = header;
  if (!out.ends_with("\n")) out += "\n";
  for (const auto& t : tables) {
    out += "\n## " + t.title + "\n\n";
    if (!t.before.empty()) out += t.before + (t.before.ends_with("\n") ? "\n" : "\n\n");
    out += kMarker;
    for (const auto& k : t.keys) out += " " + k;
    out += " -->\n|";
    for (const auto& h : t.headers) out += " " + h + " |";
    out += "\n|";
    for (std::size_t i = 0; i < t.headers.size(); ++i) out += i < 2 ? ":--|" : "--:|";
    out += "\n";
    for (const auto& row : t.rows) {
      out += "|";
      for (const auto& c : row) out += " " + c.text + " |";
      out += "\n";
    }
    if (!t.after.empty()) out += "\n" + t.after + (t.after.ends_with("\n") ? "" : "\n");
  }
  return out;
}

std::vector<ParsedTable> parse_page(const std::string& markdown, const std::string& where) {
  std::vector<ParsedTable> out;
  std::istringstream in(markdown);
  std::string line;
  std::string title;
  std::size_t n = 0;
  std::vector<std::string> lines;
  while (std::getline(in, line)) lines.push_back(line);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    n = i + 1;
    const std::string l = trim(lines[i]);
    if (l.starts_with("## ")) {
      title = trim(l.substr(3));
      continue;
    }
    if (!l.starts_with(kMarker)) continue;
    ParsedTable t;
    t.title = title;
    t.line = n;
    std::string keys = l.substr(std::string(kMarker).size());
    if (!keys.ends_with("-->")) throw std::invalid_argument(where + ":" + std::to_string(n) + ": unterminated marker");
    std::istringstream ks(keys.substr(0, keys.size() - 3));
    for (std::string k; ks >> k;) t.keys.push_back(k);
    if (t.keys.size() < 2) throw std::invalid_argument(where + ":" + std::to_string(n) + ": marker names no columns");
    // Header and separator rows, then data rows until the first non-table line.
    if (i + 2 >= lines.size() || !trim(lines[i + 1]).starts_with("|") || !trim(lines[i + 2]).starts_with("|")) {
      throw std::invalid_argument(where + ":" + std::to_string(n) + ": marker not followed by a table");
    }
    for (std::size_t h : {i + 1, i + 2}) {
      if (split_row(lines[h]).size() != t.keys.size()) {
        throw std::invalid_argument(where + ":" + std::to_string(h + 1) + ": " +
                                    std::to_string(split_row(lines[h]).size()) + " cells, the marker names " +
                                    std::to_string(t.keys.size()) + " columns");
      }
    }
    std::size_t j = i + 3;
    for (; j < lines.size() && trim(lines[j]).starts_with("|"); ++j) {
      auto cells = split_row(lines[j]);
      if (cells.size() != t.keys.size()) {
        throw std::invalid_argument(where + ":" + std::to_string(j + 1) + ": " + std::to_string(cells.size()) +
                                    " cells, expected " + std::to_string(t.keys.size()));
      }
      t.rows.push_back(std::move(cells));
    }
    i = j - 1;
    out.push_back(std::move(t));
  }
  return out;
}

CheckResult compare(const std::vector<PageTable>& fresh, const std::vector<ParsedTable>& page, double rtol) {
  CheckResult r;
  auto diff = [&](const std::string& s) { r.differences.push_back(s); };
  std::vector<bool> page_used(page.size(), false);
  for (const auto& f : fresh) {
    std::size_t pi = page.size();
    for (std::size_t i = 0; i < page.size(); ++i) {
      if (page[i].title == f.title && !page_used[i]) {
        pi = i;
        break;
      }
    }
    if (pi == page.size()) {
      diff("table '" + f.title + "': not in the page");
      continue;
    }
    page_used[pi] = true;
    const ParsedTable& p = page[pi];
    if (p.keys != f.keys) {
      std::string a;
      std::string b;
      for (const auto& k : p.keys) a += " " + k;
      for (const auto& k : f.keys) b += " " + k;
      diff("table '" + f.title + "': columns differ (page:" + a + "; matrix:" + b + ")");
      continue;
    }
    std::map<std::string, std::size_t> page_rows;
    for (std::size_t i = 0; i < p.rows.size(); ++i) page_rows[row_name(p.rows[i])] = i;
    std::map<std::string, bool> seen;
    for (const auto& row : f.rows) {
      std::vector<std::string> texts;
      for (const auto& c : row) texts.push_back(c.text);
      const std::string name = row_name(texts);
      seen[name] = true;
      const auto it = page_rows.find(name);
      if (it == page_rows.end()) {
        diff("table '" + f.title + "', row '" + name + "': not in the page");
        continue;
      }
      const auto& cells = p.rows[it->second];
      for (std::size_t c = 2; c < row.size(); ++c) {
        const std::string at = "table '" + f.title + "', row '" + name + "', column " + f.keys[c] + ": ";
        if (!row[c].value) {
          if (cells[c] != row[c].text) diff(at + "page '" + cells[c] + "', now '" + row[c].text + "'");
          continue;
        }
        ++r.numbers;
        const auto pv = parse_number(cells[c]);
        if (!pv) {
          diff(at + "page '" + cells[c] + "' is not a number, now " + row[c].text);
          continue;
        }
        const double v = *row[c].value;
        const double tol = half_unit(cells[c]) * (1.0 + 1e-9) + rtol * std::fabs(v);
        if (!(std::fabs(*pv - v) <= tol)) {
          char buf[160];
          std::snprintf(buf, sizeof buf, "page %s, now %s (exact %.9g; relative difference %.2g)", cells[c].c_str(),
                        row[c].text.c_str(), v, v != 0.0 ? std::fabs(*pv - v) / std::fabs(v) : std::fabs(*pv));
          diff(at + buf);
        }
      }
    }
    for (const auto& row : p.rows) {
      if (!seen.contains(row_name(row))) {
        diff("table '" + f.title + "', row '" + row_name(row) + "': in the page, not in the matrix");
      }
    }
  }
  for (std::size_t i = 0; i < page.size(); ++i) {
    if (!page_used[i]) diff("table '" + page[i].title + "': in the page, not in the matrix");
  }
  return r;
}

}  // namespace hil::report
