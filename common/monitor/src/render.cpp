#include "hil/monitor/render.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace hil::monitor {

namespace {

std::string fmt_us(const Json& v) {
  if (!v.is_number()) return "-";
  const double x = v.get<double>();
  char b[32];
  if (x < 1000.0) {
    std::snprintf(b, sizeof b, "%.0fus", x);
  } else if (x < 1e6) {
    std::snprintf(b, sizeof b, "%.2fms", x * 1e-3);
  } else {
    std::snprintf(b, sizeof b, "%.2fs", x * 1e-6);
  }
  return b;
}

std::string fmt_num(const Json& v, int decimals = 0) {
  if (!v.is_number()) return "-";
  char b[32];
  std::snprintf(b, sizeof b, "%.*f", decimals, v.get<double>());
  return b;
}

std::string str(const Json& v) { return v.is_string() ? v.get<std::string>() : "-"; }

std::string pad(std::string s, std::size_t w) {
  if (s.size() > w) s = s.substr(0, w > 1 ? w - 1 : w) + (w > 1 ? "~" : "");
  s.resize(w, ' ');
  return s;
}

std::string endpoints(const Json& list) {
  std::string out;
  for (const auto& e : list) {
    if (!out.empty()) out += ",";
    out += e["process"].is_string() ? e["process"].get<std::string>() : "?";
    if (e.contains("liveliness") && e["liveliness"] == "lost") out += "(LOST)";
  }
  return out.empty() ? "-" : out;
}

}  // namespace

std::string render_text(const Json& s) {
  std::ostringstream o;
  const Json& rig = s["rig"];
  o << "hil monitor  rig " << str(rig["name"]) << " (" << str(rig["mode"]) << ", domain "
    << fmt_num(rig["domain_id"]) << ", " << fmt_num(rig["rate_hz"]) << " Hz)   uptime " << fmt_num(s["uptime_s"], 1)
    << " s   window " << fmt_num(s["window_s"], 2) << " s   snapshot " << fmt_num(s["seq"]) << "\n";

  const Json& m = s["metrics"];
  o << "deadline misses " << fmt_num(m["deadline_miss"]) << " (offered " << fmt_num(m["deadline_miss_offered"])
    << ", requested " << fmt_num(m["deadline_miss_requested"]) << ")   liveliness lost "
    << fmt_num(m["liveliness_lost"]) << "   processes " << fmt_num(m["processes_alive"]) << "/"
    << fmt_num(m["processes"]) << " alive   safe state " << fmt_num(m["safe_state"]) << "\n\n";

  const Json& loop = s["loop"];
  o << "LOOP  sensor_frame -> valve_command (source timestamps)\n";
  o << "  window  p50 " << pad(fmt_us(loop["window"]["p50_us"]), 9) << "p99 " << pad(fmt_us(loop["window"]["p99_us"]), 9)
    << "max " << pad(fmt_us(loop["window"]["max_us"]), 9) << "n " << fmt_num(loop["window"]["samples"]) << "\n";
  o << "  total   p50 " << pad(fmt_us(loop["total"]["p50_us"]), 9) << "p99 " << pad(fmt_us(loop["total"]["p99_us"]), 9)
    << "max " << pad(fmt_us(loop["total"]["max_us"]), 9) << "n " << fmt_num(loop["total"]["samples"])
    << "   back at a plant-side reader: p99 " << fmt_us(loop["rx_total"]["p99_us"]) << "   unanswered frames "
    << fmt_num(loop["unanswered"]) << "\n";
  const Json& edges = loop["histogram"]["edges_us"];
  const Json& counts = loop["histogram"]["counts"];
  std::uint64_t peak = 0;
  std::size_t first = counts.size(), last = 0;
  for (std::size_t i = 0; i < counts.size(); ++i) {
    const auto c = counts[i].get<std::uint64_t>();
    peak = std::max(peak, c);
    if (c > 0) {
      first = std::min(first, i);
      last = i;
    }
  }
  if (peak > 0) {
    // Merge neighbouring bins so that at most 12 rows show.
    const std::size_t span = last - first + 1;
    const std::size_t step = (span + 11) / 12;
    std::vector<std::pair<std::string, std::uint64_t>> rows;
    std::uint64_t rpeak = 0;
    for (std::size_t i = first; i <= last; i += step) {
      std::uint64_t c = 0;
      const std::size_t hi = std::min(i + step, counts.size());
      for (std::size_t k = i; k < hi; ++k) c += counts[k].get<std::uint64_t>();
      rows.emplace_back(fmt_us(edges[i]) + "-" + fmt_us(edges[hi]), c);
      rpeak = std::max(rpeak, c);
    }
    for (const auto& [label, c] : rows) {
      const auto bar = static_cast<std::size_t>(std::llround(40.0 * static_cast<double>(c) / static_cast<double>(rpeak)));
      o << "  " << pad(label, 18) << std::string(bar, '#') << (c > 0 && bar == 0 ? "." : "") << " " << c << "\n";
    }
  } else {
    o << "  (no joined frame yet)\n";
  }

  // The final snapshot (end of a run, --summary-out) is read for the whole
  // run: samples and latency since the start instead of the last window.
  const bool whole_run = s.contains("final") && s["final"].is_boolean() && s["final"].get<bool>();
  o << "\nTOPICS" << (whole_run ? " (whole run)" : "") << "\n";
  o << "  " << pad("topic", 15) << pad("writers -> readers", 44) << pad(whole_run ? "samples" : "rate/cfg Hz", 13)
    << pad("latency p50/p99/max", 26) << pad("dl miss o/r", 12) << pad("lost", 6) << "live\n";
  for (const auto& t : s["topics"]) {
    const std::string wr = endpoints(t["writers"]) + " -> " + endpoints(t["readers"]);
    const std::string rate = whole_run ? fmt_num(t["samples_total"])
                                       : fmt_num(t["rate_hz"]) + "/" + fmt_num(t["configured_rate_hz"]);
    const Json& l = whole_run ? t["latency_total_us"] : t["latency_us"];
    const std::string lat = fmt_us(l["p50_us"]) + "/" + fmt_us(l["p99_us"]) + "/" + fmt_us(l["max_us"]);
    const char* off = whole_run ? "offered_total" : "offered";
    const char* req = whole_run ? "requested_total" : "requested";
    const std::string dl = fmt_num(t["deadline_missed"][off]) + "/" + fmt_num(t["deadline_missed"][req]);
    const auto lost = t["lost"]["monitor_gaps"].get<std::uint64_t>() + t["lost"]["monitor_lost"].get<std::uint64_t>();
    const std::string live = t["liveliness_lost"].get<std::uint64_t>() > 0 ? "LOST x" + fmt_num(t["liveliness_lost"])
                                                                            : "ok";
    o << "  " << pad(t["key"].get<std::string>(), 15) << pad(wr, 44) << pad(rate, 13) << pad(lat, 26) << pad(dl, 12)
      << pad(std::to_string(lost), 6) << live << "\n";
  }

  o << "\nPROCESSES\n";
  o << "  " << pad("process", 18) << pad("host", 12) << pad("state", 11) << pad("cycles", 9) << pad("Hz", 7)
    << pad("compute p50/p99/max", 24) << pad("cpu%", 6) << pad("rss MB", 8) << pad("lost", 6) << pad("rej", 5)
    << "live\n";
  for (const auto& p : s["processes"]) {
    std::string comp = "-";
    if (p["compute_us"].is_object()) {
      comp = fmt_us(p["compute_us"]["p50_us"]) + "/" + fmt_us(p["compute_us"]["p99_us"]) + "/" +
             fmt_us(p["compute_us"]["max_us"]);
    }
    const std::string rss = p["rss_bytes"].is_number() ? fmt_num(Json(p["rss_bytes"].get<double>() / 1048576.0), 1)
                                                        : "-";
    std::string live = str(p["liveliness"]);
    if (p["health_stale"].is_boolean() && p["health_stale"].get<bool>()) live += " (health stale)";
    o << "  " << pad(str(p["name"]), 18) << pad(str(p["host"]), 12) << pad(str(p["state"]), 11)
      << pad(fmt_num(p["cycles"]), 9) << pad(fmt_num(p["cycle_rate_hz"]), 7) << pad(comp, 24)
      << pad(fmt_num(p["cpu_percent"], 1), 6) << pad(rss, 8) << pad(fmt_num(p["samples_lost"]), 6)
      << pad(fmt_num(p["rejected_inputs"]), 5) << live << "\n";
    // Why inputs were rejected, when some were.
    if (p.contains("rejected_by_reason") && p["rejected_by_reason"].is_object() && !p["rejected_by_reason"].empty()) {
      o << "      rejected:";
      for (const auto& [reason, n] : p["rejected_by_reason"].items()) o << " " << reason << " " << n.get<std::uint64_t>();
      if (p["last_rejection"].is_string()) o << " (last: " << p["last_rejection"].get<std::string>() << ")";
      o << "\n";
    }
    // What the plausibility checks found (frames per check), when they found something.
    if (p.contains("detected_by_check") && p["detected_by_check"].is_object() && !p["detected_by_check"].empty()) {
      o << "      plausibility:";
      for (const auto& [check, n] : p["detected_by_check"].items()) o << " " << check << " " << n.get<std::uint64_t>();
      if (p["last_detection"].is_string()) o << " (last: " << p["last_detection"].get<std::string>() << ")";
      o << "\n";
    }
  }
  if (s.contains("thresholds")) {
    o << "\nTHRESHOLDS\n";
    for (const auto& t : s["thresholds"]) {
      o << "  " << pad(t["expr"].get<std::string>(), 32) << "actual " << pad(fmt_num(t["actual"], 3), 12)
        << (t["violated"].get<bool>() ? "FAIL" : "ok") << "\n";
    }
  }
  return o.str();
}

}  // namespace hil::monitor
