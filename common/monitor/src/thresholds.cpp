#include "hil/monitor/thresholds.h"

#include <cctype>
#include <cmath>
#include <stdexcept>

namespace hil::monitor {

namespace {

std::string trim(const std::string& s) {
  std::size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return s.substr(b, e - b);
}

Threshold parse_one(const std::string& raw) {
  const std::string text = trim(raw);
  static const char* ops[] = {">=", "<=", "==", "!=", ">", "<"};
  for (const char* op : ops) {
    const auto pos = text.find(op);
    if (pos == std::string::npos) continue;
    Threshold t;
    t.text = text;
    t.metric = trim(text.substr(0, pos));
    t.op = op;
    const std::string num = trim(text.substr(pos + std::char_traits<char>::length(op)));
    if (t.metric.empty()) throw std::invalid_argument("--fail-on '" + text + "': no metric before " + op);
    for (char c : t.metric) {
      if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '/' || c == '-')) {
        throw std::invalid_argument("--fail-on '" + text + "': metric '" + t.metric + "' has a bad character");
      }
    }
    std::size_t used = 0;
    try {
      t.value = std::stod(num, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (num.empty() || used != num.size() || !std::isfinite(t.value)) {
      throw std::invalid_argument("--fail-on '" + text + "': '" + num + "' is not a number");
    }
    return t;
  }
  throw std::invalid_argument("--fail-on '" + text + "': expected METRIC OP NUMBER with OP one of > >= < <= == !=");
}

std::optional<double> metric_value(const Json& snapshot, const std::string& metric) {
  if (!snapshot.contains("metrics")) return std::nullopt;
  const Json& m = snapshot["metrics"];
  const auto it = m.find(metric);
  if (it == m.end() || !it->is_number()) return std::nullopt;
  return it->get<double>();
}

bool trips(const Threshold& t, const std::optional<double>& v) {
  if (!v) return t.op == "<" || t.op == "<=" || t.op == "!=";
  const double a = *v;
  if (t.op == ">") return a > t.value;
  if (t.op == ">=") return a >= t.value;
  if (t.op == "<") return a < t.value;
  if (t.op == "<=") return a <= t.value;
  if (t.op == "==") return a == t.value;
  return a != t.value;
}

}  // namespace

std::vector<Threshold> parse_thresholds(const std::string& text) {
  std::vector<Threshold> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const auto comma = text.find(',', start);
    const std::string part = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (!trim(part).empty()) out.push_back(parse_one(part));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (out.empty()) throw std::invalid_argument("--fail-on '" + text + "': no condition");
  return out;
}

std::vector<Threshold> parse_thresholds(const std::vector<std::string>& texts) {
  std::vector<Threshold> out;
  for (const auto& t : texts) {
    auto v = parse_thresholds(t);
    out.insert(out.end(), v.begin(), v.end());
  }
  return out;
}

std::vector<Violation> evaluate(const std::vector<Threshold>& thresholds, const Json& snapshot) {
  std::vector<Violation> out;
  for (const auto& t : thresholds) {
    const auto v = metric_value(snapshot, t.metric);
    if (trips(t, v)) out.push_back({t, v});
  }
  return out;
}

Json thresholds_json(const std::vector<Threshold>& thresholds, const Json& snapshot) {
  Json a = Json::array();
  for (const auto& t : thresholds) {
    const auto v = metric_value(snapshot, t.metric);
    Json j;
    j["expr"] = t.text;
    j["metric"] = t.metric;
    j["actual"] = v ? Json(*v) : Json(nullptr);
    j["violated"] = trips(t, v);
    a.push_back(std::move(j));
  }
  return a;
}

}  // namespace hil::monitor
