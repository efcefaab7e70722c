#pragma once
/// @file csv_export.h
/// A session as CSV files (PlotJuggler, pandas, a spreadsheet):
///
///  - one file per topic, `<topic with '/' as '_'>.csv` (hil_plant_state.csv):
///    columns source_ns, reception_ns, sequence, then every field of the type
///    flattened (types.h: "stamp.frame_seq", "raw[3]", a sequence as JSON text);
///    doubles with 17 significant digits (exact round trip);
///  - run.csv: `hil sim`'s run CSV joined per frame_seq (run_join.h), written
///    by hil::run::RunCsvWriter, so it is byte for byte what `hil sim --out`
///    and `hil launch --out` write for the same run. Only when the session has
///    the four per-frame topics.

#include <cstdint>
#include <string>
#include <vector>

#include "hil/recording/run_join.h"
#include "hil/recording/session.h"

namespace hil::recording {

struct CsvExportOptions {
  std::vector<std::string> topics;  ///< empty: every topic
  bool per_topic = true;            ///< the per-topic files
  bool run_csv = true;              ///< run.csv when possible
};

struct CsvExportResult {
  std::vector<std::string> files;   ///< written, in order
  bool run_written = false;
  std::string run_skipped;          ///< why run.csv was not written ("" if it was or was not asked for)
  JoinCounts run;
  UndecodableLog undecodable;       ///< messages whose bytes did not decode (left out), each once
};

/// Creates `dir` if needed. @throws UnknownTopicError, SessionError, std::runtime_error (output)
CsvExportResult export_csv(const SessionReader& session, const std::string& dir, const CsvExportOptions& options = {});

/// The per-topic file name of a topic ("hil/plant_state" -> "hil_plant_state.csv").
std::string csv_file_name(const std::string& topic);

}  // namespace hil::recording
