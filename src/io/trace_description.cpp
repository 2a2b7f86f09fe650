#include "fqcheck/io/trace_description.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "fqcheck/core/units.hpp"

namespace fqcheck::io {
namespace {

SourceLocation at(const std::string& file, const toml::source_region& r, std::string key) {
  return {file, static_cast<long>(r.begin.line), static_cast<long>(r.begin.column), std::move(key)};
}

struct Ctx {
  std::string file;

  [[noreturn]] void fail(const toml::node& n, const std::string& key,
                         const std::string& msg) const {
    throw InputError(at(file, n.source(), key), msg);
  }

  void only_keys(const toml::table& t, const std::string& prefix,
                 std::initializer_list<std::string_view> allowed) const {
    for (const auto& [k, v] : t) {
      bool ok = false;
      for (auto a : allowed) ok = ok || k.str() == a;
      if (!ok) {
        std::string list;
        for (auto a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
        fail(v, prefix + std::string(k.str()), fmt::format("unknown key (allowed: {})", list));
      }
    }
  }

  std::optional<std::string> string(const toml::table& t, std::string_view key,
                                    const std::string& prefix) const {
    const auto* n = t.get(key);
    if (!n) return std::nullopt;
    if (!n->is_string()) fail(*n, prefix + std::string(key), "must be a string");
    return n->value<std::string>();
  }

  std::optional<double> number(const toml::table& t, std::string_view key,
                               const std::string& prefix) const {
    const auto* n = t.get(key);
    if (!n) return std::nullopt;
    if (!n->is_number()) fail(*n, prefix + std::string(key), "must be a number");
    const double v = *n->value<double>();
    if (!std::isfinite(v)) fail(*n, prefix + std::string(key), "must be finite");
    return v;
  }

  std::optional<bool> boolean(const toml::table& t, std::string_view key,
                              const std::string& prefix) const {
    const auto* n = t.get(key);
    if (!n) return std::nullopt;
    if (!n->is_boolean()) fail(*n, prefix + std::string(key), "must be true or false");
    return n->value<bool>();
  }

  const toml::table* table(const toml::table& t, std::string_view key,
                           const std::string& prefix) const {
    const auto* n = t.get(key);
    if (!n) return nullptr;
    if (!n->is_table()) fail(*n, prefix + std::string(key), "must be a table");
    return n->as_table();
  }

  SignConvention convention(const toml::table& t, std::string_view key, const std::string& prefix,
                            SignConvention dflt) const {
    auto s = string(t, key, prefix);
    if (!s) return dflt;
    if (*s == "thesis") return SignConvention::thesis;
    if (*s == "standard") return SignConvention::standard;
    fail(*t.get(key), prefix + std::string(key),
         fmt::format("'{}' is not a sign convention (thesis or standard)", *s));
  }

  std::optional<std::string> unit(const toml::table& t, const std::string& prefix) const {
    auto u = string(t, "unit", prefix);
    if (!u) return std::nullopt;
    auto n = normalise_header_unit(*u);
    if (!n) fail(*t.get("unit"), prefix + "unit", fmt::format("unknown unit '{}'", *u));
    return n;
  }
};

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
  Ctx ctx{source_name.empty() ? std::string("<description>") : source_name};
  toml::table root;
  try {
    root = toml::parse(toml_text, ctx.file);
  } catch (const toml::parse_error& e) {
    throw InputError(at(ctx.file, e.source(), ""), std::string(e.description()));
  }
  TraceDescription d;
  d.source = ctx.file;
  ctx.only_keys(
      root, "",
      {"file", "time", "conventions", "channels", "segments", "metadata", "keep_unmapped"});
  if (auto f = ctx.string(root, "file", "")) d.data_file = std::filesystem::path(*f);
  d.keep_unmapped = ctx.boolean(root, "keep_unmapped", "").value_or(false);

  if (const auto* t = ctx.table(root, "time", "")) {
    ctx.only_keys(*t, "time.", {"column", "unit", "scale"});
    d.time.where = at(ctx.file, t->source(), "time");
    if (auto c = ctx.string(*t, "column", "time.")) d.time.column = *c;
    if (d.time.column.empty()) ctx.fail(*t->get("column"), "time.column", "must not be empty");
    d.time.unit = ctx.unit(*t, "time.");
    if (d.time.unit && lookup_unit(*d.time.unit)->dimension != Dimension::time) {
      ctx.fail(*t->get("unit"), "time.unit", fmt::format("'{}' is not a time unit", *d.time.unit));
    }
    d.time.scale = ctx.number(*t, "scale", "time.").value_or(1.0);
    if (!(d.time.scale > 0.0)) ctx.fail(*t->get("scale"), "time.scale", "must be > 0");
  } else {
    d.time.where = {ctx.file, 0, 0, "time"};
  }

  if (const auto* t = ctx.table(root, "conventions", "")) {
    ctx.only_keys(*t, "conventions.", {"aileron", "rudder"});
    d.aileron_convention = ctx.convention(*t, "aileron", "conventions.", SignConvention::thesis);
    d.rudder_convention = ctx.convention(*t, "rudder", "conventions.", SignConvention::thesis);
  }

  if (const auto* t = ctx.table(root, "channels", "")) {
    for (const auto& [k, v] : *t) {
      const std::string name(k.str());
      const std::string prefix = "channels." + name + ".";
      const auto canon = canonical_unit_of(name);
      if (!canon) {
        ctx.fail(v, "channels." + name,
                 fmt::format("unknown channel (canonical channels: {})", canonical_list()));
      }
      if (!v.is_table()) ctx.fail(v, "channels." + name, "must be a table");
      const auto& c = *v.as_table();
      ctx.only_keys(c, prefix,
                    {"column", "unit", "scale", "offset", "sign", "convention", "optional"});
      ChannelMapping m;
      m.channel = name;
      m.where = at(ctx.file, c.source(), "channels." + name);
      auto col = ctx.string(c, "column", prefix);
      if (!col || col->empty()) ctx.fail(v, prefix + "column", "required (the CSV column name)");
      m.column = *col;
      m.unit = ctx.unit(c, prefix);
      if (m.unit) {
        const auto dim = lookup_unit(*m.unit)->dimension;
        const auto want = lookup_unit(*canon)->dimension;
        if (dim != want) {
          ctx.fail(*c.get("unit"), prefix + "unit",
                   fmt::format("'{}' is a {} unit; {} needs {} ({})", *m.unit, dimension_name(dim),
                               name, dimension_name(want), *canon));
        }
      }
      m.scale = ctx.number(c, "scale", prefix).value_or(1.0);
      if (m.scale == 0.0) ctx.fail(*c.get("scale"), prefix + "scale", "must not be zero");
      m.offset = ctx.number(c, "offset", prefix).value_or(0.0);
      if (auto s = ctx.number(c, "sign", prefix)) {
        if (*s != 1.0 && *s != -1.0) ctx.fail(*c.get("sign"), prefix + "sign", "must be 1 or -1");
        m.sign = static_cast<int>(*s);
      }
      if (c.get("convention")) {
        if (!is_control(name)) {
          ctx.fail(*c.get("convention"), prefix + "convention",
                   "only control channels (delta_*) have a sign convention");
        }
        m.convention = ctx.convention(c, "convention", prefix, SignConvention::thesis);
      }
      m.optional = ctx.boolean(c, "optional", prefix).value_or(false);
      d.channels.push_back(std::move(m));
    }
  }

  if (const auto* n = root.get("segments")) {
    if (!n->is_array_of_tables())
      ctx.fail(*n, "segments", "must be an array of tables [[segments]]");
    std::size_t i = 0;
    for (const auto& e : *n->as_array()) {
      ++i;
      const auto& s = *e.as_table();
      const std::string prefix = fmt::format("segments[{}].", i);
      ctx.only_keys(s, prefix, {"id", "kind", "start_s", "end_s", "magnitude_deg"});
      DescribedSegment seg;
      seg.where = at(ctx.file, s.source(), fmt::format("segments[{}]", i));
      seg.id = ctx.string(s, "id", prefix).value_or(fmt::format("segment {}", i));
      auto kind = ctx.string(s, "kind", prefix);
      if (!kind) ctx.fail(e, prefix + "kind", "required (e.g. \"rudder-doublet\")");
      if (!parse_maneuver_kind(*kind, seg.kind)) {
        ctx.fail(*s.get("kind"), prefix + "kind", fmt::format("unknown maneuver kind '{}'", *kind));
      }
      auto start = ctx.number(s, "start_s", prefix);
      if (!start) ctx.fail(e, prefix + "start_s", "required");
      seg.start_s = *start;
      if (auto end = ctx.number(s, "end_s", prefix)) {
        if (!(*end > seg.start_s)) ctx.fail(*s.get("end_s"), prefix + "end_s", "must be > start_s");
        seg.end_s = *end;
      }
      if (auto m = ctx.number(s, "magnitude_deg", prefix)) seg.magnitude_deg = *m;
      d.segments.push_back(std::move(seg));
    }
  }

  if (const auto* t = ctx.table(root, "metadata", "")) {
    for (const auto& [k, v] : *t) {
      if (!v.is_string()) ctx.fail(v, "metadata." + std::string(k.str()), "must be a string");
      d.metadata[std::string(k.str())] = *v.value<std::string>();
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
  // Time.
  std::optional<std::size_t> tk = find_index(d.time.column);
  if (!tk && d.time.column == "time") tk = find_index("t");
  if (!tk) {
    auto where = d.time.where;
    if (where.line == 0) where = {table.source, table.header_line, 1, where.key};
    throw InputError(where, fmt::format("time column '{}' not found in {} (columns: {})",
                                        d.time.column, table.source, columns_list()));
  }
  auto& tcol = table.columns[*tk];
  const auto tunit = resolve_unit(tcol, d.time.unit, place(d.time.where)).value_or("s");
  const auto tinfo = lookup_unit(tunit);
  if (!tinfo || tinfo->dimension != Dimension::time) {
    throw InputError({table.source, table.header_line, tcol.header_column, tcol.header},
                     fmt::format("time column unit '{}' is not a time unit", tunit));
  }
  const double to_s = tinfo->to_canonical * d.time.scale;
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
  if (d.keep_unmapped) {
    for (std::size_t k = 0; k < table.columns.size(); ++k) {
      if (used[k]) continue;
      auto& col = table.columns[k];
      for (const auto& c : out) {
        if (c.name == col.name) {
          throw InputError(
              {table.source, table.header_line, col.header_column, col.header},
              fmt::format("unmapped column '{}' clashes with channel {}", col.header, c.name));
        }
      }
      out.push_back({col.name, col.unit, std::move(col.values)});
    }
  }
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
  return apply_trace_description(read_csv_file(*path, options), d);
}

}  // namespace fqcheck::io
