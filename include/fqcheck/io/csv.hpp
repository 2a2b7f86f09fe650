#pragma once
// CSV time histories: a streaming reader made for real recorded files, and the writer used by
// `fqcheck simulate`. The format is documented in docs/trace-format.md.
//
// Reader
//   * Preamble: blank lines and comment lines (first non-blank character '#') are skipped
//     anywhere; comments before the header are kept in CsvTable::comments. A UTF-8 BOM is
//     skipped. Line ends LF or CRLF (a CR elsewhere in a line is rejected).
//   * Delimiter: ',' ';' or TAB, the one occurring most often (outside quotes) in the header
//     row; ties resolved in that order. One delimiter per file.
//   * Units, in this order of precedence per column:
//       1. brackets in the header, `beta [deg]` (`name []` = explicitly dimensionless);
//       2. a second header row of units (`beta,p` / `deg,deg/s`): the row after the header is
//          a unit row when none of its fields is a number and at least one is non-empty and
//          not a missing-value token; every field must then be a known unit (core/units.hpp
//          spelling or a suffix token below) or empty;
//       3. a suffix token, name + "_" + token (longest token wins): deg, rad, deg_s, rad_s,
//          ft_s2, m_s2, g, s, ms, min, ft_s, m_s, kt, pct (= %);
//     otherwise the column has no unit (unit_given = false, unit = "", i.e. dimensionless).
//   * Fields: surrounding blanks trimmed; "..." quoting with "" for a quote, delimiters allowed
//     inside quotes (not line breaks). Numbers are parsed exactly with std::from_chars
//     (shortest round trip; a leading '+' is accepted). Missing values: an empty field, NaN,
//     nan, NAN, NA, N/A, null -> kept as NaN and counted per column (first line kept).
//     Infinite values ("inf") are rejected: a recorded sample is never infinite.
//   * Streaming: the input is read in 1 MiB chunks; only one line is held besides the parsed
//     columns. Column storage is reserved from the size hint (file size) and the first data
//     line's length.
//   * Every rejection is an InputError with file, 1-based line and column (byte offset within
//     the line) and the CSV column name as key: text in a numeric field, truncated or over-long
//     rows (field count differs from the header), duplicate or empty column names, unknown
//     units, unterminated quotes, NUL bytes or other control characters (binary data), a line
//     longer than max_line_bytes (default 1 MiB; the reader stops reading there), empty file,
//     header without data rows.
//   * The time column (the first header column whose name is one of time_column_names) is
//     checked while streaming: finite, not missing, strictly increasing; a duplicate or a
//     decrease is an error at that field.
//
// Writer
//   write_trace_csv writes, with CsvWriteOptions::metadata_comments (the default), `# fqcheck
//   trace v1` and one `# key = value` comment line per metadata entry (newlines and
//   backslashes escaped) before the header; without it a plain CSV whose first line is the
//   header (what pandas.read_csv, numpy.genfromtxt(names=True), csv.DictReader and
//   spreadsheets expect; `fqcheck simulate` writes this and puts the metadata in a JSON
//   sidecar, report/trace_output.hpp). Then `time_s,<name>_<token>,...` (units in the names:
//   a unit without a token in brackets, `name [ft]`; a dimensionless "" channel as the bare
//   name) and one row per sample with the shortest round-trip representation
//   (std::to_chars); NaN is written as "NaN". Output goes to the stream in chunks of about
//   1 MiB (the text is never built whole). read_trace_csv restores the same Trace exactly
//   (values, names, units; the metadata when it was written as comments).
#include <cstddef>
#include <filesystem>
#include <iosfwd>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "fqcheck/core/trace.hpp"

namespace fqcheck::io {

struct CsvColumn {
  std::string name;    // header name with the unit part removed, e.g. "beta"
  std::string header;  // the header text as written, e.g. "beta_deg"
  std::string unit;    // core/units.hpp spelling, "" when none given
  bool unit_given = false;
  long header_column = 1;  // 1-based byte column of the name in the header line
  std::vector<double> values;
  std::size_t missing_count = 0;  // NaN / empty / NA fields
  long first_missing_line = 0;    // 0 when none
};

struct CsvTable {
  std::string source;  // file name used in messages
  char delimiter = ',';
  bool unit_row = false;  // units came from a second header row
  long header_line = 0;
  long first_data_line = 0;
  long last_line = 0;
  std::vector<std::string> comments;  // comment lines before the header, '#' removed, trimmed
  std::vector<CsvColumn> columns;
  std::optional<std::size_t> time_column;  // index into columns, see CsvReadOptions
  std::size_t rows() const noexcept { return columns.empty() ? 0 : columns.front().values.size(); }
  const CsvColumn* find(std::string_view name) const noexcept;  // by name, then by header
};

struct CsvReadOptions {
  std::string source_name;  // for messages; "<stream>" when empty
  std::size_t max_line_bytes = std::size_t{1} << 20;
  std::size_t size_hint_bytes = 0;  // expected input size, for reservation
  // Names recognised as the time column (after unit removal), compared case-insensitively.
  // Empty: no column is checked as time.
  std::vector<std::string> time_column_names = {"time", "t"};
};

// Throws InputError (see above). The stream is read to its end or to the first error.
CsvTable read_csv(std::istream& in, const CsvReadOptions& options = {});
// Opens the file (InputError when it cannot be opened), size hint from the file size.
CsvTable read_csv_file(const std::filesystem::path& path, CsvReadOptions options = {});

// A Trace from a table: time from the time column (converted to s; InputError when there is
// none, or when its unit is not a time), every other column as a channel with its unit,
// unconverted. Metadata from a `# fqcheck trace v1` preamble, plus "source" = table.source.
Trace table_to_trace(CsvTable table);
Trace read_trace_csv(std::istream& in, const CsvReadOptions& options = {});
Trace read_trace_csv_file(const std::filesystem::path& path, CsvReadOptions options = {});

struct CsvWriteOptions {
  // true: the metadata as `#` comment lines before the header (read back by read_trace_csv);
  // false: a plain CSV, header first (the metadata is the caller's to keep elsewhere).
  bool metadata_comments = true;
  // Entries written as if they were in the trace's metadata (same key: this value), so that a
  // caller can add provenance without copying the trace.
  std::map<std::string, std::string> extra_metadata;
};

// Throws std::invalid_argument on an infinite value (NaN is written as "NaN"); rows before it
// may already be in `out`. Stops early when `out` fails (check the stream afterwards).
void write_trace_csv(const Trace& trace, std::ostream& out, const CsvWriteOptions& options = {});

// The header fields write_trace_csv writes, as a CSV parser returns them (unquoted): "time_s",
// then one per channel in order ("beta_deg", "length_s [ft]", "count").
std::vector<std::string> trace_csv_headers(const Trace& trace);

// "deg_s" -> "deg/s", "pct" -> "%"; nullopt when not a suffix token.
std::optional<std::string> unit_from_suffix_token(std::string_view token);
// "deg/s" -> "deg_s"; nullopt when the unit has no token (then the writer uses brackets).
std::optional<std::string> suffix_token_for_unit(std::string_view unit);
// A unit spelled in a header (bracket or unit row): a core/units.hpp spelling or a token.
std::optional<std::string> normalise_header_unit(std::string_view text);

}  // namespace fqcheck::io
