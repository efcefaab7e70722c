// hil bag: inspect and export session files.
//
//   hil bag info run.db3 [--json] [--no-check]
//   hil bag export run.db3 --csv out/run_csv/            # per-topic CSVs + run.csv (hil sim's run CSV)
//   hil bag export run.db3 --mcap out/run.mcap           # Foxglove / PlotJuggler
//   hil bag export run.db3 --csv dir --topics plant_state,force_demand --no-run
//
// Exit codes: 0 done; 2 bad command line, missing / corrupt / truncated file,
// unknown topic, output not writable (message on stderr).
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <iostream>

#include "hil/app/app.h"
#include "hil/recording/csv_export.h"
#include "hil/recording/info.h"
#include "hil/recording/mcap.h"
#include "hil/recording/session.h"

int main(int argc, char** argv) {
  namespace rec = hil::recording;
  CLI::App cli{"hil bag: inspect and export session files (hil record)"};
  cli.require_subcommand(1);
  std::string log_level = "info";
  cli.add_option("--log-level", log_level, hil::app::kLogLevels);

  std::string file;
  bool json = false, no_check = false;
  auto* info = cli.add_subcommand("info", "duration, start/end, per-topic type, count, rate and losses");
  info->add_option("file", file, "session file")->required();
  info->add_flag("--json", json, "print JSON instead of a table");
  info->add_flag("--no-check", no_check, "skip SQLite's integrity check (it reads the whole file)");

  std::string csv_dir, mcap_out;
  std::vector<std::string> topics;
  bool no_run = false, run_only = false;
  std::size_t chunk_kb = 1024;
  auto* exp = cli.add_subcommand("export", "export to CSV (per topic + the run CSV) and/or MCAP");
  exp->add_option("file", file, "session file")->required();
  exp->add_option("--csv", csv_dir, "directory for the CSV files");
  exp->add_option("--mcap", mcap_out, "MCAP file to write");
  exp->add_option("--topics", topics, "only these topics (names or rig keys)")->delimiter(',');
  exp->add_flag("--no-run", no_run, "CSV: no run.csv");
  exp->add_flag("--run-only", run_only, "CSV: only run.csv");
  exp->add_option("--chunk-kb", chunk_kb, "MCAP chunk size [KiB]")->capture_default_str();

  CLI11_PARSE(cli, argc, argv);
  try {
    hil::app::setup_logging("bag", log_level);
    rec::SessionReader session(file);
    if (info->parsed()) {
      const auto j = rec::session_info(session, !no_check);
      if (json) {
        std::cout << j.dump(2) << "\n";
      } else {
        std::cout << rec::format_info(j);
      }
      if (j.contains("integrity") && j["integrity"].get<std::string>() != "ok") {
        std::cerr << "hil bag: error: " << file << ": corrupt session file (integrity check: "
                  << j["integrity"].get<std::string>() << ")\n";
        return 2;
      }
      return 0;
    }
    if (csv_dir.empty() && mcap_out.empty()) throw std::invalid_argument("export: give --csv DIR and/or --mcap FILE");
    if (!csv_dir.empty()) {
      rec::CsvExportOptions o;
      o.topics = topics;
      o.per_topic = !run_only;
      o.run_csv = !no_run;
      const auto r = rec::export_csv(session, csv_dir, o);
      for (const auto& f : r.files) spdlog::info("wrote {}", f);
      if (r.run_written) {
        spdlog::info("run.csv: {} rows ({} frames incomplete, {} duplicate samples, {} gain sets)", r.run.rows,
                     r.run.incomplete, r.run.duplicates, r.run.gains_sets);
      } else if (!r.run_skipped.empty()) {
        spdlog::warn("no run.csv: {}", r.run_skipped);
      }
      if (!r.undecodable.empty()) {
        spdlog::warn("CSV: {} message(s) did not decode as their topic's type and were left out: {}",
                     r.undecodable.total(), r.undecodable.summary());
      }
    }
    if (!mcap_out.empty()) {
      rec::McapExportOptions o;
      o.topics = topics;
      o.chunk_size = chunk_kb * 1024;
      const auto r = rec::export_mcap(session, mcap_out, o);
      spdlog::info("wrote {}: {} messages on {} channels in {} chunks", mcap_out, r.messages, r.channels, r.chunks);
      if (!r.undecodable.empty()) {
        spdlog::warn("MCAP: {} message(s) did not decode as their topic's type and were left out: {}",
                     r.undecodable.total(), r.undecodable.summary());
      }
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "hil bag: error: " << e.what() << (std::string(e.what()).ends_with("\n") ? "" : "\n");
    return 2;
  }
}
