#pragma once
/// @file run_csv.h
/// Run CSV writing and reading. Values are written with 17 significant
/// digits so a file round-trips every double exactly (lockstep rig runs are
/// compared with `hil sim` runs bit for bit through these files).

#include <cstdio>
#include <string>
#include <vector>

#include "hil/run/run_row.h"

namespace hil::run {

class RunCsvWriter {
 public:
  /// @throws std::runtime_error naming the path if it cannot be opened.
  explicit RunCsvWriter(const std::string& path);
  ~RunCsvWriter();
  RunCsvWriter(const RunCsvWriter&) = delete;
  RunCsvWriter& operator=(const RunCsvWriter&) = delete;

  void write(const RunRow& row);
  /// Flushes and closes; @throws std::runtime_error on a write error (full disk).
  void close();

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
};

/// A CSV table read back: header names and rows of doubles.
struct CsvTable {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  /// Index of a column. @throws std::invalid_argument if absent.
  std::size_t column(const std::string& name) const;
};

/// @throws std::runtime_error naming file:line on a malformed file.
CsvTable read_csv(const std::string& path);

}  // namespace hil::run
