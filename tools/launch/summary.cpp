#include "summary.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdio>
#include <sstream>

#include "hil/run/report.h"

namespace hil::launch {

namespace {

std::string fmt_us(double us) {
  char b[32];
  std::snprintf(b, sizeof b, "%.0f us", us);
  return b;
}

std::string state_text(const ProcessReport* r) {
  if (r == nullptr || !r->seen) return "-";
  return std::string(transport::to_string(r->last.state()));
}

}  // namespace

RunSummary summarize(const LaunchPlan& plan, const LaunchOptions& options, const std::vector<Child>& children,
                     const RunOutcome& outcome, const RunEnd& end) {
  const rig::RigConfig& rig = plan.rig;
  const bool collect = plan.collect;
  const bool interrupted = outcome.stop_signal != 0;
  RunSummary s;
  s.failures = outcome.failures;
  const auto& counts = end.counts;
  const bool complete = !collect || counts.rows == rig.step_count();
  if (collect && !complete && !interrupted && s.failures.empty()) {
    const std::string why = "the collected run is incomplete: " + std::to_string(counts.rows) + " of " +
                            std::to_string(rig.step_count()) + " rows (" + std::to_string(counts.incomplete_rows) +
                            " frames missing a part)";
    if (rig.mode == rig::TimingMode::lockstep) {
      s.failures.push_back(why);
    } else {
      spdlog::warn("{} (real-time mode: frames the controllers skipped have no row)", why);
    }
  }

  const std::string label = rig.scenario.name;
  std::ostringstream out;
  out << "\n== hil launch: rig '" << rig.name << "' (" << rig.source << "), " << rig::to_string(rig.mode)
      << ", scenario '" << rig.scenario.name << "', " << rig.step_count() << " steps at " << rig.scenario.sim.rate_hz
      << " Hz ==\n";
  if (collect && counts.rows > 0) out << run::format_metrics_table({{label, end.summary}});
  char line[512];
  const double sim_s = static_cast<double>(counts.rows) * rig.period_s();
  if (collect) {
    std::snprintf(line, sizeof line, "rows: %llu of %zu collected (%llu incomplete)",
                  static_cast<unsigned long long>(counts.rows), rig.step_count(),
                  static_cast<unsigned long long>(counts.incomplete_rows));
    out << line;
    if (end.loop_wall_s > 0) {
      std::snprintf(line, sizeof line, "; loop %.3f s wall for %.3f s simulated (%.2fx real time, %.0f steps/s)",
                    end.loop_wall_s, sim_s, sim_s / end.loop_wall_s, static_cast<double>(counts.rows) / end.loop_wall_s);
      out << line;
    }
    out << "\n";
  }
  if (const auto& latency = end.latency) {
    out << "loop latency (valve command at the launcher - sensor frame stamp): ";
    if (latency->samples == 0) {
      out << "no commands\n";
    } else {
      out << "p50 " << fmt_us(latency->p50_us) << ", p99 " << fmt_us(latency->p99_us) << ", max "
          << fmt_us(latency->max_us) << " (" << latency->samples << " of " << rig.step_count() << " frames answered, "
          << latency->over_period << " later than one period)"
          << (rig.mode == rig::TimingMode::lockstep ? " [lockstep: stamps are simulated time, not meaningful]" : "")
          << "\n";
    }
  }
  std::snprintf(line, sizeof line, "%-18s %-26s %8s %-11s %9s %9s %9s %7s %9s\n", "process", "exit", "restarts",
                "state", "cycles", "deadline", "held", "lost", "rejected");
  out << line;
  std::uint64_t total_deadline = 0;
  std::uint64_t total_safe = 0;
  nlohmann::json procs = nlohmann::json::array();
  for (const auto& c : children) {
    const auto it = end.reports.find(c.spec.name);
    const ProcessReport* r = it == end.reports.end() ? nullptr : &it->second;
    std::string exit_text = c.last_exit ? c.last_exit->text() : "not started";
    if (c.stopped_by_launcher && c.last_exit) exit_text += c.kill_sent ? " (killed)" : " (stopped)";
    const auto num = [&](std::uint64_t v) { return r && r->seen ? std::to_string(v) : std::string("-"); };
    std::snprintf(line, sizeof line, "%-18s %-26s %8d %-11s %9s %9s %9s %7s %9s\n", c.spec.name.c_str(),
                  exit_text.c_str(), c.restarts, state_text(r).c_str(), num(r ? r->last.cycle_count() : 0).c_str(),
                  num(r ? r->last.deadline_missed() : 0).c_str(), num(r ? r->last.held_cycles() : 0).c_str(),
                  num(r ? r->last.samples_lost() : 0).c_str(), num(r ? r->last.rejected_inputs() : 0).c_str());
    out << line;
    nlohmann::json pj{{"name", c.spec.name},       {"executable", c.spec.path},
                      {"role", std::string(rig::to_string(c.spec.role))},
                      {"restarts", c.restarts},    {"exit", exit_text},
                      {"stopped_by_launcher", c.stopped_by_launcher}};
    if (c.last_exit) {
      pj["exit_code"] = c.last_exit->signaled ? -1 : c.last_exit->code;
      pj["signal"] = c.last_exit->signaled ? c.last_exit->signal : 0;
    }
    if (r && r->seen) {
      total_deadline += r->last.deadline_missed();
      total_safe += r->safe_entries;
      pj["state"] = std::string(transport::to_string(r->last.state()));
      pj["cycles"] = r->last.cycle_count();
      pj["deadline_missed"] = r->last.deadline_missed();
      pj["held_cycles"] = r->last.held_cycles();
      pj["samples_lost"] = r->last.samples_lost();
      pj["rejected_inputs"] = r->last.rejected_inputs();
      pj["safe_state_entries"] = r->safe_entries;
      pj["detail"] = r->last.detail().to_string();
    }
    procs.push_back(pj);
  }
  const std::uint64_t safe_entries = std::max(total_safe, end.collector_safe_entries);
  // The DDS deadline misses of the run itself: the counts as they were when
  // the plant ended the run (a deadline keeps counting while the processes
  // shut down, which is not the rig missing its rate).
  std::optional<std::uint64_t> deadline_in_run;
  if (!end.reports_at_end.empty()) {
    std::uint64_t n = 0;
    for (const auto& [name, r] : end.reports_at_end) n += r.seen ? r.last.deadline_missed() : 0;
    deadline_in_run = n;
  }
  out << "deadline misses (DDS, all processes): " << total_deadline;
  if (deadline_in_run) out << " (" << *deadline_in_run << " until the end of the run)";
  out << "; safe state: "
      << (safe_entries == 0 ? std::string("never entered") : "entered " + std::to_string(safe_entries) + " times");
  for (const auto& [name, r] : end.reports) {
    if (r.safe_entries > 0) out << " [" << name << ": " << r.safe_detail << "]";
  }
  out << "\n";
  if (end.shm_removed.empty() && end.shm_left.empty()) {
    out << "/dev/shm: nothing left behind\n";
  } else {
    if (!end.shm_removed.empty()) out << "/dev/shm: removed " << end.shm_removed.size() << " Fast DDS files of killed processes\n";
    if (!end.shm_left.empty()) {
      out << "/dev/shm: " << end.shm_left.size()
          << " Fast DDS files the rig's processes used are still there, in use by another live process:";
      for (const auto& n : end.shm_left) out << " " << n;
      out << "\n";
    }
  }

  // The result from what happened (verdict.h): not "ok" after restarts, a
  // safe state, rejected inputs or frames without a row.
  RunFacts facts;
  facts.interrupted = interrupted;
  facts.stop_signal = outcome.stop_signal;
  facts.failures = s.failures;
  facts.observer_failures = outcome.observer_failures;
  for (const auto& c : children) facts.restarts += c.restarts;
  facts.safe_state_entries = safe_entries;
  for (const auto& [name, r] : end.reports) {
    facts.rejected_inputs += r.seen ? r.last.rejected_inputs() : 0;
    if (r.seen && r.last.cpu_demotions() > 0) {
      facts.cpu_demotions.push_back("process '" + name + "': the CPU watchdog demoted " +
                                    std::to_string(r.last.cpu_demotions()) +
                                    " thread(s) that held a CPU past realtime.cpu_budget");
    }
  }
  facts.incomplete_rows = collect && rig.mode == rig::TimingMode::realtime ? counts.incomplete_rows : 0;
  s.verdict = judge_run(facts);
  const std::string result(to_string(s.verdict.result));
  out << "result: " << result;
  if (interrupted) out << " (" << outcome.end_reason << ", exit code " << s.verdict.exit_code << ")";
  if (s.verdict.result == RunResult::degraded) out << " (exit code " << s.verdict.exit_code << ")";
  out << "\n";
  for (const auto& f : s.verdict.reasons) out << "  " << f << "\n";
  s.text = out.str();

  // As hil sim's (label, metrics, scenario, controller_mode, steps, real_time_factor, csv), then the rig's.
  nlohmann::json j = collect ? run::metrics_json({label, end.summary}) : nlohmann::json{{"label", label}};
  j["scenario"] = rig.scenario.source;
  j["controller_mode"] = config::to_string(rig.scenario.controller.mode);
  j["valve"] = run::valve_json(rig.scenario.plant);
  j["steps"] = counts.rows;
  j["real_time_factor"] = end.loop_wall_s > 0 ? sim_s / end.loop_wall_s : 0.0;
  if (!options.out_csv.empty()) j["csv"] = options.out_csv;
  if (!options.monitor_summary.empty()) j["monitor_summary"] = options.monitor_summary;
  j["rig"] = rig.source;
  j["rig_name"] = rig.name;
  j["mode"] = std::string(rig::to_string(rig.mode));
  j["rows_expected"] = rig.step_count();
  j["incomplete_rows"] = counts.incomplete_rows;
  j["loop_wall_s"] = end.loop_wall_s;
  j["run_wall_s"] = outcome.run_wall_s;
  j["steps_per_s"] = end.loop_wall_s > 0 ? static_cast<double>(counts.rows) / end.loop_wall_s : 0.0;
  j["deadline_missed"] = total_deadline;
  if (deadline_in_run) j["deadline_missed_until_end_of_run"] = *deadline_in_run;
  j["safe_state_entries"] = safe_entries;
  j["processes"] = procs;
  if (const auto& latency = end.latency) {
    j["loop_latency_us"] = {
        {"samples", latency->samples},
        {"p50", latency->p50_us},
        {"p90", latency->p90_us},
        {"p99", latency->p99_us},
        {"p999", latency->p999_us},
        {"max", latency->max_us},
        {"mean", latency->mean_us},
        {"over_period", latency->over_period},
        {"unanswered_frames", rig.step_count() > latency->samples ? rig.step_count() - latency->samples : 0}};
  }
  j["shm_removed"] = end.shm_removed;
  j["result"] = result;
  j["failures"] = s.failures;
  j["result_reasons"] = s.verdict.reasons;
  s.metrics = std::move(j);
  return s;
}

}  // namespace hil::launch
