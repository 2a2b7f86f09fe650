#include "fqcheck/io/trace_description.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "fqcheck/core/units.hpp"
#include "fqcheck/io/atomic_file.hpp"
#include "fqcheck/io/internal/toml_reader.hpp"

namespace fqcheck::io {
namespace {

using reading::TableReader;

SignConvention read_convention(const TableReader& r, std::string_view key, SignConvention dflt) {
  const auto s = r.optional_string(key);
  if (!s) return dflt;
  if (*s == "thesis") return SignConvention::thesis;
  if (*s == "standard") return SignConvention::standard;
  r.fail(*r.find(key), key,
         fmt::format("'{}' is not a sign convention (thesis or standard)", printable(*s)));
}

// `unit` of a [time] or [channels.X] table: a known unit (core/units.hpp or a header token).
std::optional<std::string> read_unit(const TableReader& r) {
  const auto u = r.optional_string("unit");
  if (!u) return std::nullopt;
  auto n = normalise_header_unit(*u);
  if (!n) r.fail(*r.find("unit"), "unit", fmt::format("unknown unit '{}'", printable(*u)));
  return n;
}

std::string non_empty_string(const TableReader& r, std::string_view key, std::string_view what) {
  auto s = r.string(key);
  if (s.empty()) r.fail(*r.find(key), key, fmt::format("must not be empty ({})", what));
  return s;
}

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    auto lower = [](char c) { return (c >= 'A' && c <= 'Z') ? char(c - 'A' + 'a') : c; };
    if (lower(a[i]) != lower(b[i])) return false;
  }
  return true;
}

std::optional<std::string_view> canonical_unit_of(std::string_view channel) {
  for (const auto& [name, unit] : canonical_channel_units()) {
    if (name == channel) return unit;
  }
  return std::nullopt;
}

std::string canonical_list() {
  std::string list;
  for (const auto& [name, unit] : canonical_channel_units()) {
    list += (list.empty() ? "" : ", ") + std::string(name);
  }
  return list;
}

bool is_control(std::string_view channel) {
  return channel.starts_with("delta_");
}

}  // namespace

std::string_view sign_convention_name(SignConvention c) {
  return c == SignConvention::thesis ? "thesis" : "standard";
}

const std::vector<std::pair<std::string_view, std::string_view>>& canonical_channel_units() {
  static const std::vector<std::pair<std::string_view, std::string_view>> kUnits{
      {channels::sideslip, "deg"},     {channels::roll_rate, "deg/s"},
      {channels::yaw_rate, "deg/s"},   {channels::bank, "deg"},
      {channels::heading, "deg"},      {channels::lateral_acceleration, "ft/s^2"},
      {channels::aileron, "deg"},      {channels::rudder, "deg"},
      {channels::rudder_pilot, "deg"}, {channels::rudder_augmentation, "deg"},
  };
  return kUnits;
}

TraceDescription parse_trace_description(std::string_view toml_text, std::string source_name) {
  const std::string file = source_name.empty() ? std::string("<description>") : source_name;
  const toml::table root = reading::parse_document(toml_text, file);
  TraceDescription d;
  d.source = file;
  const TableReader r(
      root, file, "",
      {"file", "keep_unmapped", "time", "csv", "conventions", "channels", "segments", "metadata"});
  if (r.has("file")) d.data_file = std::filesystem::path(non_empty_string(r, "file", "a CSV path"));
  d.keep_unmapped = r.boolean("keep_unmapped", false);

  if (const auto* t = r.optional_subtable("time")) {
    const TableReader tr(*t, file, "time", {"column", "unit", "scale", "format"});
    d.time.where = tr.location();
    if (tr.has("column")) d.time.column = non_empty_string(tr, "column", "the CSV time column");
    d.time.unit = read_unit(tr);
    if (d.time.unit && lookup_unit(*d.time.unit)->dimension != Dimension::time) {
      tr.fail(*tr.find("unit"), "unit", fmt::format("'{}' is not a time unit", *d.time.unit));
    }
    d.time.scale = tr.optional_finite_number("scale").value_or(1.0);
    if (!(d.time.scale > 0.0)) tr.fail(*tr.find("scale"), "scale", "must be > 0");
    if (const auto f = tr.optional_string("format")) {
      const auto format = parse_csv_time_format(*f);
      if (!format) {
        tr.fail(
            *tr.find("format"), "format",
            fmt::format("unknown time format '{}' (auto, number, irig, iso8601)", printable(*f)));
      }
      d.time.format = *format;
    }
    if (d.time.format == CsvTimeFormat::irig || d.time.format == CsvTimeFormat::iso8601) {
      for (const std::string_view key : {"unit", "scale"}) {
        if (tr.has(key)) {
          tr.fail(*tr.find(key), key,
                  fmt::format("applies to numbers only: time.format = \"{}\" reads time stamps",
                              csv_time_format_name(d.time.format)));
        }
      }
    }
  } else {
    d.time.where = {file, 0, 0, "time"};
  }

  if (const auto* t = r.optional_subtable("csv")) {
    const TableReader cr(*t, file, "csv", {"decimal"});
    if (const auto dec = cr.optional_string("decimal")) {
      if (*dec != "." && *dec != ",") {
        cr.fail(*cr.find("decimal"), "decimal",
                fmt::format("'{}' is not a decimal separator (\".\" or \",\")", printable(*dec)));
      }
      d.decimal_separator = dec->front();
    }
  }

  if (const auto* t = r.optional_subtable("conventions")) {
    const TableReader cr(*t, file, "conventions", {"aileron", "rudder"});
    d.aileron_convention = read_convention(cr, "aileron", SignConvention::thesis);
    d.rudder_convention = read_convention(cr, "rudder", SignConvention::thesis);
  }

  if (const auto* t = r.optional_subtable("channels")) {
    std::vector<std::string> names;
    for (const auto& [name, unit] : canonical_channel_units()) names.emplace_back(name);
    const TableReader channels(*t, file, "channels", names);  // unknown channels refused
    for (const auto& [k, v] : *t) {
      const std::string name(k.str());
      const std::string path = channels.key_path(name);
      const auto canon = *canonical_unit_of(name);
      const TableReader c(reading::expect_table(v, file, path), file, path,
                          {"column", "unit", "scale", "offset", "sign", "convention", "optional"});
      ChannelMapping m;
      m.channel = name;
      m.where = c.location();
      m.column = non_empty_string(c, "column", "the CSV column name");
      m.unit = read_unit(c);
      if (m.unit) {
        const auto dim = lookup_unit(*m.unit)->dimension;
        const auto want = lookup_unit(canon)->dimension;
        if (dim != want) {
          c.fail(*c.find("unit"), "unit",
                 fmt::format("'{}' is a {} unit; {} needs {} ({})", *m.unit, dimension_name(dim),
                             name, dimension_name(want), canon));
        }
      }
      m.scale = c.optional_finite_number("scale").value_or(1.0);
      if (m.scale == 0.0) c.fail(*c.find("scale"), "scale", "must not be zero");
      m.offset = c.optional_finite_number("offset").value_or(0.0);
      if (const auto sign = c.optional_finite_number("sign")) {
        if (*sign != 1.0 && *sign != -1.0) c.fail(*c.find("sign"), "sign", "must be 1 or -1");
        m.sign = static_cast<int>(*sign);
      }
      if (c.has("convention")) {
        if (!is_control(name)) {
          c.fail(*c.find("convention"), "convention",
                 "only control channels (delta_*) have a sign convention");
        }
        m.convention = read_convention(c, "convention", SignConvention::thesis);
      }
      m.optional = c.boolean("optional", false);
      d.channels.push_back(std::move(m));
    }
  }

  if (const auto* a = r.optional_array("segments")) {
    std::size_t i = 0;
    for (const auto& e : *a) {
      const std::string path = e.is_table() ? reading::element_path("segments", *e.as_table(), i)
                                            : fmt::format("segments[{}]", i);
      const TableReader s(reading::expect_table(e, file, path), file, path,
                          {"id", "kind", "start_s", "end_s", "magnitude_deg"});
      DescribedSegment seg;
      seg.where = s.location();
      seg.id = s.optional_string("id").value_or(fmt::format("segment {}", i + 1));
      const auto kind = s.string("kind");
      if (!parse_maneuver_kind(kind, seg.kind)) {
        s.fail(*s.find("kind"), "kind",
               fmt::format("unknown maneuver kind '{}' (rudder-step, rudder-pulse, "
                           "rudder-doublet, aileron-step, aileron-pulse, aileron-doublet, "
                           "bank-release)",
                           printable(kind)));
      }
      seg.start_s = s.finite_number("start_s");
      if (const auto end = s.optional_finite_number("end_s")) {
        if (!(*end > seg.start_s)) s.fail(*s.find("end_s"), "end_s", "must be > start_s");
        seg.end_s = *end;
      }
      if (const auto m = s.optional_finite_number("magnitude_deg")) seg.magnitude_deg = *m;
      d.segments.push_back(std::move(seg));
      ++i;
    }
  }

  if (const auto* t = r.optional_subtable("metadata")) {
    for (const auto& [k, v] : *t) {
      d.metadata[std::string(k.str())] =
          reading::expect_string(v, file, "metadata." + reading::key_segment(k.str()));
    }
  }
  // Each canonical channel once (TOML already rejects duplicate keys).
  return d;
}

TraceDescription read_trace_description_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError({path.string(), 0, 0, ""}, "cannot open file");
  std::ostringstream text;
  text << in.rdbuf();
  auto d = parse_trace_description(text.str(), path.string());
  if (d.data_file && d.data_file->is_relative()) d.data_file = path.parent_path() / *d.data_file;
  return d;
}

TraceDescription default_trace_description() {
  TraceDescription d;
  d.source = "<default description>";
  d.time.column = "time";
  d.keep_unmapped = true;
  for (const auto& [name, unit] : canonical_channel_units()) {
    ChannelMapping m;
    m.channel = std::string(name);
    m.column = std::string(name);
    m.optional = true;
    m.where = {d.source, 0, 0, "channels." + std::string(name)};
    d.channels.push_back(std::move(m));
  }
  return d;
}

ChannelMapOverride parse_channel_map_override(std::string_view text) {
  auto fail = [&](std::size_t col, const std::string& msg) -> void {
    throw InputError({"", 0, static_cast<long>(col) + 1, "--map"},
                     fmt::format("'{}': {}", text, msg));
  };
  const auto eq = text.find('=');
  if (eq == std::string_view::npos) fail(0, "expected NAME=COLUMN[:UNIT]");
  ChannelMapOverride o;
  o.channel = std::string(text.substr(0, eq));
  if (o.channel != "time" && !canonical_unit_of(o.channel)) {
    fail(0, fmt::format("unknown channel '{}' (time, {})", o.channel, canonical_list()));
  }
  auto rest = text.substr(eq + 1);
  const auto colon = rest.rfind(':');
  if (colon != std::string_view::npos) {
    const auto spelled = rest.substr(colon + 1);
    auto unit = normalise_header_unit(spelled);
    if (!unit) fail(eq + 1 + colon + 1, fmt::format("unknown unit '{}'", spelled));
    const auto dim = lookup_unit(*unit)->dimension;
    const auto want = o.channel == "time" ? Dimension::time
                                          : lookup_unit(*canonical_unit_of(o.channel))->dimension;
    if (dim != want) {
      fail(eq + 1 + colon + 1, fmt::format("'{}' is a {} unit; {} needs {}", *unit,
                                           dimension_name(dim), o.channel, dimension_name(want)));
    }
    o.unit = *unit;
    rest = rest.substr(0, colon);
  }
  if (rest.empty()) fail(eq + 1, "empty column name");
  o.column = std::string(rest);
  return o;
}

void apply_channel_map_overrides(TraceDescription& d,
                                 const std::vector<ChannelMapOverride>& overrides) {
  for (const auto& o : overrides) {
    if (o.channel == "time") {
      d.time.column = o.column;
      d.time.unit = o.unit;
      d.time.where = {"", 0, 0, "--map time"};
      continue;
    }
    ChannelMapping* m = nullptr;
    for (auto& c : d.channels) {
      if (c.channel == o.channel) m = &c;
    }
    if (!m) {
      d.channels.push_back({});
      m = &d.channels.back();
      m->channel = o.channel;
    }
    m->column = o.column;
    m->unit = o.unit;
    m->optional = false;
    m->where = {"", 0, 0, "--map " + o.channel};
  }
}

Trace apply_trace_description(CsvTable table, const TraceDescription& d) {
  auto find_index = [&](std::string_view name) -> std::optional<std::size_t> {
    for (std::size_t k = 0; k < table.columns.size(); ++k) {
      if (table.columns[k].name == name) return k;
    }
    for (std::size_t k = 0; k < table.columns.size(); ++k) {
      if (table.columns[k].header == name) return k;
    }
    return std::nullopt;
  };
  auto columns_list = [&] {
    std::string s;
    for (const auto& c : table.columns) s += (s.empty() ? "" : ", ") + c.header;
    return s;
  };
  auto resolve_unit = [&](const CsvColumn& col, const std::optional<std::string>& given,
                          const SourceLocation& where) -> std::optional<std::string> {
    if (given && col.unit_given && *given != col.unit &&
        conversion_factor(*given, col.unit) != 1.0) {
      throw InputError(where, fmt::format("unit '{}' contradicts the CSV header '{}' ({} in {})",
                                          *given, col.header, col.unit, table.source));
    }
    if (given) return given;
    if (col.unit_given) return col.unit;
    return std::nullopt;
  };

  // Mappings from --map or the default description have no place in a file: point at the
  // CSV header instead.
  auto place = [&](const SourceLocation& where) {
    return where.line > 0 ? where : SourceLocation{table.source, table.header_line, 1, where.key};
  };
  // Time: the reader's time column when it is the one named (in any case), else by name or
  // header text, exactly, then in any case.
  std::vector<std::string_view> time_names{d.time.column};
  if (d.time.column == "time") time_names.emplace_back("t");
  auto is_time_name = [&](const CsvColumn& c) {
    for (const auto n : time_names) {
      if (iequals(c.name, n) || iequals(c.header, n)) return true;
    }
    return false;
  };
  std::optional<std::size_t> tk;
  if (table.time_column && is_time_name(table.columns[*table.time_column])) tk = table.time_column;
  for (const auto n : time_names) {
    if (!tk) tk = find_index(n);
  }
  for (std::size_t k = 0; !tk && k < table.columns.size(); ++k) {
    if (is_time_name(table.columns[k])) tk = k;
  }
  if (!tk) {
    auto where = d.time.where;
    if (where.line == 0) where = {table.source, table.header_line, 1, where.key};
    throw InputError(where, fmt::format("time column '{}' not found in {} (columns: {})",
                                        d.time.column, table.source, columns_list()));
  }
  auto& tcol = table.columns[*tk];
  const bool stamps = tk == table.time_column && table.time_format != CsvTimeFormat::number;
  if (!stamps && tcol.holds_text()) throw text_field_error(table, tcol, "time needs numbers");
  double to_s = 1.0;
  if (stamps) {
    // Seconds from the first sample already: a unit or scale would be a contradiction.
    if (d.time.unit || d.time.scale != 1.0) {
      throw InputError(place(d.time.where),
                       fmt::format("time {} does not apply: column '{}' of {} holds {} time "
                                   "stamps (read as seconds from the first sample)",
                                   d.time.unit ? "unit '" + *d.time.unit + "'"
                                               : fmt::format("scale {}", d.time.scale),
                                   tcol.header, table.source,
                                   table.time_format == CsvTimeFormat::irig ? "IRIG" : "ISO 8601"));
    }
  } else {
    const auto tunit = resolve_unit(tcol, d.time.unit, place(d.time.where)).value_or("s");
    const auto tinfo = lookup_unit(tunit);
    if (!tinfo || tinfo->dimension != Dimension::time) {
      throw InputError({table.source, table.header_line, tcol.header_column, tcol.header},
                       fmt::format("time column unit '{}' is not a time unit", tunit));
    }
    to_s = tinfo->to_canonical * d.time.scale;
  }
  std::vector<double> time = std::move(tcol.values);
  // Normally checked while streaming (read_described_trace); re-checked after conversion
  // (an overflow or underflow of the unit factor can break it).
  for (std::size_t i = 0; i < time.size(); ++i) {
    time[i] *= to_s;
    if (!std::isfinite(time[i]) || (i > 0 && !(time[i] > time[i - 1]))) {
      throw InputError({table.source, table.first_data_line, tcol.header_column, tcol.header},
                       fmt::format("time sample {} missing, out of range or not strictly "
                                   "increasing (after conversion to s)",
                                   i + 1));
    }
  }

  std::map<std::string, std::string> metadata = d.metadata;
  metadata["source"] = table.source;
  if (d.source != "<default description>") metadata["trace_description"] = d.source;
  std::vector<Channel> out;
  std::vector<bool> used(table.columns.size(), false);
  used[*tk] = true;
  for (const auto& m : d.channels) {
    const auto k = find_index(m.column);
    if (!k) {
      if (m.optional) continue;
      throw InputError(place(m.where),
                       fmt::format("required channel {}: column '{}' not found in {} "
                                   "(columns: {})",
                                   m.channel, m.column, table.source, columns_list()));
    }
    if (used[*k] && *k != *tk) {
      throw InputError(place(m.where),
                       fmt::format("column '{}' is already mapped to another channel", m.column));
    }
    if (*k == *tk) {
      throw InputError(place(m.where), fmt::format("column '{}' is the time column", m.column));
    }
    used[*k] = true;
    auto& col = table.columns[*k];
    if (col.holds_text()) {
      throw text_field_error(table, col, fmt::format("channel {} needs numbers", m.channel));
    }
    const auto canon = std::string(*canonical_unit_of(m.channel));
    const auto unit = resolve_unit(col, m.unit, place(m.where));
    if (!unit) {
      throw InputError(place(m.where),
                       fmt::format("no unit for column '{}' of {}: give `unit` in the "
                                   "description, a header unit (e.g. {}_deg) or --map",
                                   col.header, table.source, col.name));
    }
    const auto factor = conversion_factor(*unit, canon);
    if (!factor) {
      throw InputError(place(m.where),
                       fmt::format("column '{}' is in '{}', which cannot be converted to "
                                   "{} for channel {}",
                                   col.header, *unit, canon, m.channel));
    }
    double convention_sign = 1.0;
    if (m.channel == channels::aileron) {
      if (m.convention.value_or(d.aileron_convention) == SignConvention::standard) {
        convention_sign = -1.0;
      }
    }
    const double gain = m.sign * convention_sign * *factor;
    std::vector<double> v = std::move(col.values);
    for (auto& x : v) {
      x = gain * (x * m.scale + m.offset);
      if (std::isinf(x)) {
        throw InputError(place(m.where), fmt::format("column '{}': a value overflows after scale, "
                                                     "offset and unit conversion",
                                                     col.header));
      }
    }
    metadata["map." + m.channel] =
        fmt::format("{} [{}] scale {} offset {} sign {}{}", col.header, *unit, m.scale, m.offset,
                    m.sign, convention_sign < 0 ? " (standard aileron convention: flipped)" : "");
    if (col.missing_count > 0) {
      metadata["missing." + m.channel] =
          fmt::format("{} values, first at line {}", col.missing_count, col.first_missing_line);
    }
    out.push_back({m.channel, canon, std::move(v)});
  }
  if (out.empty()) {
    // Nothing of the file could be measured: an input error, not an empty analysis.
    std::string mapped;
    for (const auto& m : d.channels) mapped += (mapped.empty() ? "" : ", ") + m.column;
    throw InputError(
        {table.source, table.header_line, 1, ""},
        fmt::format(
            "no column maps to a known channel ({}); the columns are {}{}: name them as "
            "fqcheck does (beta_deg, p_deg_s, r_deg_s, phi_deg, ay_ft_s2, delta_a_deg, "
            "delta_r_deg, ...) or map them with a trace description (--describe, "
            "[channels.NAME] column = ...) or --map NAME=COLUMN[:UNIT]",
            canonical_list(), columns_list(),
            d.source == "<default description>" || mapped.empty()
                ? std::string()
                : fmt::format(" (the description maps {}, all optional and absent)", mapped)));
  }
  // Unmapped columns: kept (keep_unmapped) or dropped; text ones are never channels, and are
  // named in a note either way.
  std::vector<std::size_t> skipped_text;
  for (std::size_t k = 0; k < table.columns.size(); ++k) {
    if (used[k]) continue;
    auto& col = table.columns[k];
    if (col.holds_text()) {
      if (text_is_decimal_comma(table, col)) throw text_field_error(table, col, "");
      skipped_text.push_back(k);
      continue;
    }
    if (!d.keep_unmapped) continue;
    for (const auto& c : out) {
      if (c.name == col.name) {
        throw InputError(
            {table.source, table.header_line, col.header_column, col.header},
            fmt::format("unmapped column '{}' clashes with channel {}", col.header, c.name));
      }
    }
    out.push_back({col.name, col.unit, std::move(col.values)});
  }
  table.time_column = tk;  // the column used, for the time-base note
  if (!stamps) table.time_format = CsvTimeFormat::number;
  for (auto& [key, note] : csv_reading_notes(table, skipped_text)) metadata["note." + key] = note;
  return Trace(std::move(time), std::move(out), std::move(metadata));
}

Trace read_described_trace(const TraceDescription& d,
                           const std::optional<std::filesystem::path>& csv_path) {
  const auto path = csv_path ? csv_path : d.data_file;
  if (!path) {
    throw InputError({d.source, 0, 0, "file"}, "no data file: give `file = ...` or a CSV path");
  }
  CsvReadOptions options;
  options.time_column_names = {d.time.column};
  if (d.time.column == "time") options.time_column_names.push_back("t");
  options.time_format = d.time.format;
  options.decimal_separator = d.decimal_separator;
  return apply_trace_description(read_csv_file(*path, options), d);
}

}  // namespace fqcheck::io
