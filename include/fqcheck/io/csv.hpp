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
//   * Decimal comma (CsvReadOptions::decimal_separator = ','): "1,25" is 1.25. Needs a ';' or
//     TAB delimiter (with ',' as delimiter it is ambiguous: an error at the header); a number
//     with a '.' in such a file ("1.234", a thousands separator or a decimal point?) is an
//     error at that field. Without the option a field such as "1,25" is text (the message of
//     a column that must hold numbers then suggests csv.decimal = ",").
//   * Text columns: a column whose first non-missing field is not a number (an IRIG time
//     string "212:13:31:52.350", an event marker "EVT1") is read as text: its values are NaN,
//     its first text field is kept (CsvColumn::text, first_text_*). A column of numbers with
//     a text field further down keeps its numbers and records that field (text_count > 0):
//     either cannot be used as a channel (the user of the table raises text_field_error at
//     the first text field), but neither stops the file from being read when it is not used.
//     Control characters (binary data) are rejected in every field.
//   * Every rejection is an InputError with file, 1-based line and column (byte offset within
//     the line) and the CSV column name as key: text in a numeric field, truncated or over-long
//     rows (field count differs from the header), duplicate or empty column names, unknown
//     units, unterminated quotes, NUL bytes or other control characters (binary data), a line
//     longer than max_line_bytes (default 1 MiB; the reader stops reading there), empty file,
//     header without data rows.
//   * The time column (the header column whose name or header text is one of
//     time_column_names, compared case-insensitively: time, Time, TIME, t; two such columns
//     are an error) is checked while streaming: finite, not missing, strictly increasing; a
//     duplicate or a decrease is an error at that field. Its format (CsvTimeFormat) is numbers
//     (in the column's unit), IRIG time of year "ddd:hh:mm:ss.sss" (day of year 1-366, hours
//     0-23, minutes and seconds 0-59, any number of fraction digits after '.' or ',') or ISO
//     8601 date and time "2026-12-15T10:31:52.350Z" ('T' or one blank between date and time;
//     zone "Z", "+hh:mm", "+hhmm" or "+hh", or none: then every stamp must have none and they
//     are read as one zone). With CsvTimeFormat::automatic (the default) the first time field
//     decides: a number, else an IRIG stamp, else an ISO 8601 stamp, else an error. Time
//     stamps are converted to seconds from the first sample (exactly: whole seconds in
//     integers, the fractions subtracted apart), so t = 0 at the first row; the first stamp is
//     kept as written (CsvTable::time_origin). IRIG time has no year: a record across New
//     Year decreases and is refused.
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

#include "fqcheck/core/error.hpp"
#include "fqcheck/core/trace.hpp"

namespace fqcheck::io {

// The format of the time column's fields (see above).
enum class CsvTimeFormat { automatic, number, irig, iso8601 };
std::string_view csv_time_format_name(CsvTimeFormat f);  // "auto", "number", "irig", "iso8601"
std::optional<CsvTimeFormat> parse_csv_time_format(std::string_view name);

struct CsvColumn {
  std::string name;    // header name with the unit part removed, e.g. "beta"
  std::string header;  // the header text as written, e.g. "beta_deg"
  std::string unit;    // core/units.hpp spelling, "" when none given
  bool unit_given = false;
  long header_column = 1;  // 1-based byte column of the name in the header line
  std::vector<double> values;
  std::size_t missing_count = 0;  // NaN / empty / NA fields
  long first_missing_line = 0;    // 0 when none
  // Text (see above): `text` when the first non-missing field is not a number (values all
  // NaN); text_count > 0 with `text` false: numbers with text fields further down.
  bool text = false;
  std::size_t text_count = 0;  // fields that are not numbers
  long first_text_line = 0;    // 0 when none
  long first_text_column = 0;  // 1-based byte column of that field
  std::string first_text;      // that field as written (at most 64 bytes, then "...")
  bool holds_text() const noexcept { return text_count > 0; }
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
  // The time column's format as read (number, irig or iso8601); for time stamps the first one
  // as written (t = 0 there) and its line.
  CsvTimeFormat time_format = CsvTimeFormat::number;
  std::string time_origin;
  long time_origin_line = 0;
  char decimal_separator = '.';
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
  CsvTimeFormat time_format = CsvTimeFormat::automatic;
  char decimal_separator = '.';  // '.' or ',' (std::invalid_argument otherwise)
};

// Throws InputError (see above). The stream is read to its end or to the first error.
CsvTable read_csv(std::istream& in, const CsvReadOptions& options = {});
// Opens the file (InputError when it cannot be opened), size hint from the file size.
CsvTable read_csv_file(const std::filesystem::path& path, CsvReadOptions options = {});

// The InputError for a column that holds text where numbers are needed, at its first text
// field, keyed by the column's header: "'abc' is not a number", with a hint when the text looks
// like a decimal comma ("1,25") or a time stamp, and `use` (e.g. "channel beta needs numbers")
// in parentheses when not empty. Precondition: column.holds_text().
InputError text_field_error(const CsvTable& table, const CsvColumn& column, std::string_view use);

// True for a text column whose first text field reads as a number with a decimal comma ("1,25")
// in a file read with a decimal point: numbers in the other convention, which a reader refuses
// (text_field_error, with the csv.decimal hint) rather than skipping them as text.
bool text_is_decimal_comma(const CsvTable& table, const CsvColumn& column);

// The notes a reader of `table` reports (each also stored in a Trace's metadata as
// "note.<key>"): "text_columns" for the text columns in `skipped` (indices into columns),
// "time_base" when time came from time stamps. Empty values are left out.
std::map<std::string, std::string> csv_reading_notes(const CsvTable& table,
                                                     const std::vector<std::size_t>& skipped);

// A Trace from a table: time from the time column (converted to s; InputError when there is
// none, or when its unit is not a time; time stamps are seconds from the first sample
// already), every other column as a channel with its unit, unconverted. A text column (all
// text) is skipped with the note "note.text_columns"; a column of numbers with a text field
// is refused (text_field_error), as is a text column of decimal-comma numbers. Metadata from a `#
// fqcheck trace v1` preamble, plus "source" = table.source and the notes of csv_reading_notes.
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
