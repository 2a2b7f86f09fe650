#pragma once
// Trace description: a TOML file saying how a recorded CSV maps onto fqcheck's canonical
// channels (docs/trace-format.md has the full format and a complete example).
//
//   file = "flight_042.csv"         # optional, relative to the description
//   [time]     column = "TIME", unit = "ms", scale = 1.0, format = "auto"
//   [csv]      decimal = ","             # decimal comma (needs a ';' or TAB delimiter)
//   [conventions] aileron = "standard", rudder = "thesis"
//   [channels.beta] column = "BETA_VANE", unit = "rad", scale = 1.0, offset = 0.0, sign = -1
//   [[segments]] kind = "rudder-doublet", start_s = 10.0, end_s = 50.0, magnitude_deg = 5.0
//   [metadata] condition = "cruise1"
//
// Canonical channels (core/trace.hpp) and their canonical units: beta, phi, psi, delta_a,
// delta_r, delta_r_pilot, delta_r_sas in deg; p, r in deg/s; ay in ft/s^2. The Trace produced
// has exactly these names and units, in the thesis's sign convention (mc135-airframe.md
// section 1; thesis Ch. I, l. 322-336):
//   value_canonical = sign x convention_sign x (raw x scale + offset) x unit_factor
// with unit_factor the core/units.hpp factor to the canonical unit, `offset` in the
// channel's unit (after `scale`), sign = +1 or -1 (e.g. a reversed sensor), and
// convention_sign = -1 only for an aileron recorded in the "standard" convention (positive =
// right aileron trailing edge down, a left roll; the thesis's positive aileron = right aileron
// up, a right roll). For the rudder, "standard" and "thesis" coincide (positive = trailing
// edge left, negative yawing moment), so the convention never flips the rudder. All other
// channels are in the standard stability-axis sense already (beta + wind from the right, p
// and phi + right wing down, r + nose right, ay + right).
//
// The unit of a mapped column comes from the description or from the CSV header; both may be
// given only when they agree (a disagreement is an error, not a silent choice). A mapped
// column absent from the CSV is an error unless `optional = true`. Unmapped CSV columns are
// dropped, except with `keep_unmapped = true` (default description: kept as they are).
// Every error is an InputError naming the description file, line, column and dotted key
// (or the CSV file and column for data errors), worded as every TOML reader of fqcheck words it
// (io/internal/toml_reader.hpp: "unknown key 'colour' (known keys: ...)", "missing required
// key 'column'", "expected a number, got a string"); an unknown channel is an unknown key of
// [channels]; [[segments]] elements are named by their id ("segments.roll1.start_s", else
// "segments[0].kind").
//
// Time: the column is found by name or header text, in any case (time, Time, TIME; the default
// "time" also matches "t"). time.format (csv.hpp, CsvTimeFormat): "auto" (default: numbers,
// IRIG "ddd:hh:mm:ss.sss" or ISO 8601 stamps, decided by the first row), "number", "irig",
// "iso8601"; stamps become seconds from the first sample, and then `unit` and `scale` do not
// apply (an error when given).
//
// Text columns (csv.hpp): a column that holds text is never a channel. Mapped, it is an error
// at its first text field; unmapped, it is skipped and named in the note "note.text_columns"
// of the Trace's metadata (time stamps are described in "note.time_base"); `fqcheck analyze`
// prints these notes.
//
// A result with no canonical channel (no column of the file maps to one) is an error at the
// CSV header: nothing of the file could be measured.
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "fqcheck/core/error.hpp"
#include "fqcheck/core/maneuver.hpp"
#include "fqcheck/core/trace.hpp"
#include "fqcheck/io/csv.hpp"

namespace fqcheck::io {

enum class SignConvention { thesis, standard };
std::string_view sign_convention_name(SignConvention c);  // "thesis" / "standard"

struct ChannelMapping {
  std::string channel;              // canonical name, e.g. "beta"
  std::string column;               // CSV column (name without unit, or full header text)
  std::optional<std::string> unit;  // unit of raw x scale + offset; else the CSV header's
  double scale = 1.0;
  double offset = 0.0;
  int sign = 1;
  std::optional<SignConvention> convention;  // controls only; default from [conventions]
  bool optional = false;
  SourceLocation where;  // of the [channels.X] table (or "--map")
};

struct TimeMapping {
  std::string column = "time";
  std::optional<std::string> unit;  // else the CSV header's, else s
  double scale = 1.0;               // > 0
  CsvTimeFormat format = CsvTimeFormat::automatic;
  SourceLocation where;
};

struct DescribedSegment {
  std::string id;  // "segment 1" when not given
  ManeuverKind kind = ManeuverKind::rudder_doublet;
  double start_s = 0.0;
  double end_s = std::numeric_limits<double>::infinity();
  double magnitude_deg = std::numeric_limits<double>::quiet_NaN();  // NaN = from the data
  SourceLocation where;
};

struct TraceDescription {
  std::string source;                              // description file, for messages
  std::optional<std::filesystem::path> data_file;  // resolved against the description's folder
  TimeMapping time;
  char decimal_separator = '.';  // [csv] decimal: '.' or ','
  SignConvention aileron_convention = SignConvention::thesis;
  SignConvention rudder_convention = SignConvention::thesis;
  std::vector<ChannelMapping> channels;
  bool keep_unmapped = false;
  std::vector<DescribedSegment> segments;
  std::map<std::string, std::string> metadata;
};

// Canonical channel names accepted in [channels.X] and --map, with their canonical units.
const std::vector<std::pair<std::string_view, std::string_view>>& canonical_channel_units();

// Parses the TOML text; throws InputError (file:line:column: key: message).
TraceDescription parse_trace_description(std::string_view toml_text, std::string source_name);
// Reads the file; `file = ...` is resolved relative to the description's directory.
TraceDescription read_trace_description_file(const std::filesystem::path& path);

// No file: time column "time"/"t", every canonical channel mapped to a column of the same
// name (optional), units from the header, thesis convention, unmapped columns kept.
TraceDescription default_trace_description();

// `--map NAME=COLUMN[:UNIT]`, e.g. "beta=BETA_VANE:rad", "time=T:ms". NAME is a canonical
// channel or "time". The unit, when given, must be known (a ':' in a column name is therefore
// not supported here). Throws InputError with key "--map" and the character column.
struct ChannelMapOverride {
  std::string channel;
  std::string column;
  std::optional<std::string> unit;
};
ChannelMapOverride parse_channel_map_override(std::string_view text);
// Replaces (or adds) the mapping of each named channel; a mapping added or replaced this way is
// required (not optional) and keeps scale, offset and sign of the replaced mapping.
void apply_channel_map_overrides(TraceDescription& description,
                                 const std::vector<ChannelMapOverride>& overrides);

// The canonical Trace from a parsed table. Throws InputError.
Trace apply_trace_description(CsvTable table, const TraceDescription& description);

// Reads `csv_path` (or the description's data file) with the description's time column
// checked while streaming, then applies the description.
Trace read_described_trace(const TraceDescription& description,
                           const std::optional<std::filesystem::path>& csv_path = std::nullopt);

}  // namespace fqcheck::io
