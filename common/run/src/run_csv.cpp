#include "hil/run/run_csv.h"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace hil::run {

RunCsvWriter::RunCsvWriter(const std::string& path) : path_(path) {
  file_ = std::fopen(path.c_str(), "w");
  if (!file_) throw std::runtime_error(path + ": cannot open for writing: " + std::strerror(errno));
  std::string header;
  for (std::size_t i = 0; i < kRunColumnCount; ++i) {
    header += (i ? "," : "");
    header += kRunColumns[i];
  }
  header += "\n";
  std::fputs(header.c_str(), file_);
}

RunCsvWriter::~RunCsvWriter() {
  if (file_) std::fclose(file_);
}

void RunCsvWriter::write(const RunRow& row) {
  const auto v = row_values(row);
  for (std::size_t i = 0; i < kRunColumnCount; ++i) {
    std::fprintf(file_, i ? ",%.17g" : "%.17g", v[i]);
  }
  std::fputc('\n', file_);
}

void RunCsvWriter::close() {
  if (!file_) return;
  const bool write_error = std::ferror(file_) != 0;
  const int flush_rc = std::fflush(file_);
  const int saved_errno = errno;
  const int close_rc = std::fclose(file_);
  file_ = nullptr;
  if (write_error || flush_rc != 0 || close_rc != 0) {
    throw std::runtime_error(path_ + ": write failed (" + std::strerror(saved_errno) +
                             "); the run CSV is incomplete");
  }
}

std::size_t CsvTable::column(const std::string& name) const {
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (columns[i] == name) return i;
  }
  throw std::invalid_argument("CSV has no column '" + name + "'");
}

CsvTable read_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  CsvTable t;
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(path + ": empty file");
  {
    std::stringstream ss(line);
    std::string col;
    while (std::getline(ss, col, ',')) t.columns.push_back(col);
  }
  std::size_t line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    std::vector<double> row;
    row.reserve(t.columns.size());
    const char* p = line.c_str();
    while (*p) {
      char* end = nullptr;
      const double v = std::strtod(p, &end);
      if (end == p) throw std::runtime_error(path + ":" + std::to_string(line_no) + ": not a number");
      row.push_back(v);
      p = end;
      if (*p == ',') ++p;
    }
    if (row.size() != t.columns.size()) {
      throw std::runtime_error(path + ":" + std::to_string(line_no) + ": expected " +
                               std::to_string(t.columns.size()) + " values, found " + std::to_string(row.size()));
    }
    t.rows.push_back(std::move(row));
  }
  return t;
}

}  // namespace hil::run
