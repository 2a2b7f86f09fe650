#pragma once
// What `fqcheck simulate` writes: a Trace as CSV (io/csv.hpp, write_trace_csv), and where its
// metadata (case, condition, configuration, maneuver, integrator, sample rate, ...) goes
// (docs/results-format.md, section 4):
//
//   sidecar   the default: a plain CSV whose first line is the header (units in the column
//             names: beta_deg, p_deg_s, ay_ft_s2, `x [ft]`), so that pandas.read_csv,
//             numpy.genfromtxt(names=True), csv.DictReader and spreadsheets load it as is; the
//             metadata in the JSON document FILE.json beside FILE (schema
//             "fqcheck-trace-metadata/1": the CSV's name, size, rows and columns with their
//             units, and the trace's metadata)
//   comments  the metadata as '#' lines before the header (the form read back by
//             io::read_trace_csv with its metadata), no sidecar
//   none      a plain CSV and no metadata
// On a stream (standard output) there is no place for a sidecar: sidecar and none write the
// plain CSV alone, comments the commented form.
//
// Files are streamed and published atomically: the CSV goes in chunks of about 1 MiB to
// `.FILE.tmp.PID` in FILE's folder (the text is never built whole in memory), is fsynced,
// then the sidecar is published (io/atomic_file.hpp, write_file_atomically), then the
// temporary is renamed over FILE and the folder fsynced. A crash leaves the old FILE or the
// new one, never a partial one; between the two renames the sidecar may already be new (its
// csv.bytes and csv.rows tell). The temporary is removed on every error and on SIGINT /
// SIGTERM / SIGHUP (during the short sidecar write, write_file_atomically's own handler is in
// charge and the CSV temporary is left to the next run); temporaries of killed runs are removed
// by the next write into that folder (remove_stale_temporaries). Existing symlinks, FIFOs, devices,
// sockets or directories at FILE or FILE.json are never replaced (std::runtime_error "refusing to
// replace ..."). With comments or none an existing FILE.json is left as it is.
#include <cstdint>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "fqcheck/core/trace.hpp"

namespace fqcheck::report {

inline constexpr const char* kTraceMetadataSchemaId = "fqcheck-trace-metadata/1";

enum class TraceMetadata { sidecar, comments, none };
std::string_view trace_metadata_name(TraceMetadata m);  // "sidecar", "comments", "none"
std::optional<TraceMetadata> parse_trace_metadata(std::string_view name);

// FILE -> FILE.json ("run.csv" -> "run.csv.json").
std::filesystem::path trace_sidecar_path(const std::filesystem::path& csv);

struct TraceOutputOptions {
  TraceMetadata metadata = TraceMetadata::sidecar;
  std::string tool_version;  // written in the sidecar
  // Written with the trace's own metadata (same key: this value), e.g. the case, condition and
  // configuration of a simulation, without copying the trace.
  std::map<std::string, std::string> extra_metadata;
};

// The sidecar document of `trace` written as the CSV file `csv_file_name` (its name only, the
// sidecar lies beside it) of `csv_bytes` bytes: {schema, tool {name, version}, csv {file,
// bytes, delimiter, header_line, rows, missing_value}, columns [{header, name, unit}],
// metadata {key: value}}.
nlohmann::json trace_metadata_json(const Trace& trace, std::string_view csv_file_name,
                                   std::uintmax_t csv_bytes, const TraceOutputOptions& options);

// Writes `trace` to the file `csv` (and FILE.json for sidecar) as described above; returns
// the paths written (the CSV last, as it is published last). Throws std::invalid_argument for
// an infinite sample (nothing published) and std::runtime_error naming the path on I/O errors.
std::vector<std::filesystem::path> write_trace_files(const Trace& trace,
                                                     const std::filesystem::path& csv,
                                                     const TraceOutputOptions& options);

// Writes `trace` to a stream (no sidecar: the metadata only in the comments form). Throws
// std::runtime_error when the stream fails.
void write_trace_stream(const Trace& trace, std::ostream& out, const TraceOutputOptions& options);

}  // namespace fqcheck::report
