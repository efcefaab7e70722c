#pragma once
/// @file page.h
/// The results page: markdown tables built from run metrics, written and
/// read back (for `hil report --check`) in one format.
///
/// Each generated table is
///
///     ## <title>
///     <description, cases, ...>
///     <!-- hil-report columns: road controller rms_body_accel_mps2 ... ratio:rms_body_accel_mps2 -->
///     | Road | Controller | RMS z̈_s [m/s²] | ... | RMS z̈_s / passive |
///     |:--|:--|--:|...
///     | Road 1 (printed) | passive | 1.146 | ... | 1.00 |
///
/// The comment names each column's metric so the page can be checked (and
/// read by a program) whatever the headers say. Tables without it are
/// ignored by the parser (hand-written text is free).

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "hil/metrics/ride_metrics.h"
#include "matrix.h"

namespace hil::report {

struct Cell {
  std::string text;             ///< as shown
  std::optional<double> value;  ///< the exact number behind it (none: text only, e.g. "–")
};

struct PageTable {
  std::string title;
  std::string before;                ///< markdown between the heading and the table
  std::string after;                 ///< markdown after the table (cases, figures)
  std::vector<std::string> keys;     ///< per column: road, controller, <metric>, ratio:<metric>
  std::vector<std::string> headers;  ///< per column, for the reader
  std::vector<std::vector<Cell>> rows;
};

/// Text of a value with `digits` significant digits: fixed notation for
/// 1e-3 <= |v| < 1e6, else d.ddde±xx; "0" for zero; "NaN"/"inf" for non-finite.
std::string format_number(double v, int digits);

/// Half a unit of the last digit shown in a number's text ("1.146" -> 0.0005).
double half_unit(const std::string& text);

/// The header text of a metric column, e.g. "RMS z̈_s [m/s²]".
std::string metric_header(const std::string& metric);
/// The metric's name without its unit, e.g. "RMS z̈_s".
std::string metric_short_header(const std::string& metric);
/// One sentence on what the metric measures.
std::string metric_explanation(const std::string& metric);

/// A table's rows, one per (road, column) the road shows, in matrix order.
/// `summary(r, c)` gives the metrics of road r under column c (called for
/// shown columns and for the reference column).
using SummaryOf = std::function<const metrics::RideSummary&(std::size_t road, std::size_t column)>;
PageTable build_table(const Table& table, const SummaryOf& summary, int digits);

/// The page: `header` (markdown), then each table.
std::string render_page(const std::string& header, const std::vector<PageTable>& tables);

struct ParsedTable {
  std::string title;
  std::vector<std::string> keys;
  std::vector<std::vector<std::string>> rows;  ///< cell texts, trimmed
  std::size_t line = 0;                        ///< line of the marker comment (1-based)
};

/// The generated tables found in a page. @throws std::invalid_argument naming
/// `where`:line when a marked table is malformed (wrong cell count, no header).
std::vector<ParsedTable> parse_page(const std::string& markdown, const std::string& where);

struct CheckResult {
  std::size_t numbers = 0;              ///< numeric cells compared
  std::vector<std::string> differences; ///< one line each; empty = the page is current
};

/// Compares freshly computed tables with a parsed page: same tables, columns
/// and rows, and every number within half a unit of its last shown digit
/// plus `rtol` relative: |page − exact| <= half_unit(page) + rtol·|exact|.
CheckResult compare(const std::vector<PageTable>& fresh, const std::vector<ParsedTable>& page, double rtol);

}  // namespace hil::report
