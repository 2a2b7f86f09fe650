#include "fqcheck/report/trace_output.hpp"

#include <fmt/format.h>

#include "fqcheck/core/error.hpp"
#include "fqcheck/io/atomic_file.hpp"
#include "fqcheck/io/csv.hpp"

namespace fqcheck::report {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

void refuse_unreplaceable(const fs::path& path) {
  if (const auto kind = unreplaceable_kind(path); !kind.empty()) {
    throw IoError(fmt::format("refusing to replace {} '{}'", kind, path.string()));
  }
}

io::CsvWriteOptions csv_options(const TraceOutputOptions& options) {
  io::CsvWriteOptions o;
  o.metadata_comments = options.metadata == TraceMetadata::comments;
  if (o.metadata_comments) o.extra_metadata = options.extra_metadata;
  return o;
}

}  // namespace

std::string_view trace_metadata_name(TraceMetadata m) {
  switch (m) {
    case TraceMetadata::sidecar:
      return "sidecar";
    case TraceMetadata::comments:
      return "comments";
    case TraceMetadata::none:
      return "none";
  }
  return "sidecar";
}

std::optional<TraceMetadata> parse_trace_metadata(std::string_view name) {
  for (auto m : {TraceMetadata::sidecar, TraceMetadata::comments, TraceMetadata::none}) {
    if (trace_metadata_name(m) == name) return m;
  }
  return std::nullopt;
}

fs::path trace_sidecar_path(const fs::path& csv) {
  fs::path p = csv;
  p += ".json";
  return p;
}

json trace_metadata_json(const Trace& trace, std::string_view csv_file_name,
                         std::uintmax_t csv_bytes, const TraceOutputOptions& options) {
  json columns = json::array();
  const auto headers = io::trace_csv_headers(trace);
  columns.push_back({{"header", headers.front()}, {"name", "time"}, {"unit", "s"}});
  for (std::size_t k = 0; k < trace.channels().size(); ++k) {
    const auto& c = trace.channels()[k];
    columns.push_back({{"header", headers[k + 1]}, {"name", c.name}, {"unit", c.unit}});
  }
  json metadata = json::object();
  for (const auto& [key, value] : trace.metadata()) metadata[key] = value;
  for (const auto& [key, value] : options.extra_metadata) metadata[key] = value;
  return {{"schema", kTraceMetadataSchemaId},
          {"tool", {{"name", "fqcheck"}, {"version", options.tool_version}}},
          {"csv",
           {{"file", std::string(csv_file_name)},
            {"bytes", csv_bytes},
            {"delimiter", ","},
            {"header_line", 1},
            {"rows", trace.size()},
            {"missing_value", "NaN"}}},
          {"columns", std::move(columns)},
          {"metadata", std::move(metadata)}};
}

std::vector<fs::path> write_trace_files(const Trace& trace, const fs::path& csv,
                                        const TraceOutputOptions& options) {
  const bool sidecar = options.metadata == TraceMetadata::sidecar;
  const fs::path meta = trace_sidecar_path(csv);
  AtomicFileStream file(csv);  // checks the name, creates the folder, refuses special files
  if (sidecar) refuse_unreplaceable(meta);
  io::write_trace_csv(trace, file.stream(), csv_options(options));
  const std::uintmax_t bytes = file.finish();
  std::vector<fs::path> written;
  if (sidecar) {
    const auto doc = trace_metadata_json(trace, csv.filename().string(), bytes, options);
    write_file_atomically(meta, doc.dump(2, ' ', false, json::error_handler_t::replace) + "\n");
    written.push_back(meta);
  }
  file.publish();
  written.push_back(csv);
  return written;
}

void write_trace_stream(const Trace& trace, std::ostream& out, const TraceOutputOptions& options) {
  io::write_trace_csv(trace, out, csv_options(options));
  out.flush();
  if (!out) throw IoError("cannot write the CSV to the output stream");
}

}  // namespace fqcheck::report
