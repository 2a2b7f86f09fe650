#include "fqcheck/io/internal/toml_reader.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "fqcheck/io/atomic_file.hpp"

namespace fqcheck::io::reading {

std::string_view node_type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a float";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::date:
      return "a date";
    case toml::node_type::time:
      return "a time";
    case toml::node_type::date_time:
      return "a date-time";
    case toml::node_type::none:
      return "nothing";
  }
  return "an unknown type";
}

SourceLocation location_of(const toml::node& n, const std::string& file, std::string key) {
  const auto& src = n.source();
  return SourceLocation{file, static_cast<long>(src.begin.line),
                        static_cast<long>(src.begin.column), std::move(key)};
}

SourceLocation location_of_key(const toml::key& k, const toml::node& value, const std::string& file,
                               std::string key) {
  const auto& ks = k.source();
  if (ks.begin.line == 0) return location_of(value, file, std::move(key));
  return SourceLocation{file, static_cast<long>(ks.begin.line), static_cast<long>(ks.begin.column),
                        std::move(key)};
}

namespace {
bool is_bare_key(std::string_view s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '-';
  });
}
}  // namespace

std::string key_segment(std::string_view key) {
  if (is_bare_key(key)) return std::string(key);
  std::string quoted = "\"";
  for (char c : key) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      quoted += '\\';
      quoted += c;
    } else if (u < 0x20 || u == 0x7F) {
      quoted += fmt::format("\\u{:04X}", static_cast<unsigned>(u));
    } else {
      quoted += c;
    }
  }
  return quoted + "\"";
}

std::string element_path(std::string_view array_key, const toml::table& element, std::size_t index,
                         std::string_view key_field) {
  return element_path(array_key, element, index, key_field, nullptr);
}

std::string element_path(std::string_view array_key, const toml::table& element, std::size_t index,
                         std::string_view key_field, bool (*usable_id)(std::string_view)) {
  const auto* id = element.get_as<std::string>(key_field);
  if (id == nullptr || id->get().empty() || (usable_id && !usable_id(id->get()))) {
    return fmt::format("{}[{}]", array_key, index);
  }
  return fmt::format("{}.{}", array_key, key_segment(id->get()));
}

toml::table parse_document(std::string_view text, const std::string& source_name) {
  try {
    return toml::parse(text, source_name);
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    throw InputError(
        SourceLocation{source_name, static_cast<long>(b.line), static_cast<long>(b.column), ""},
        fmt::format("TOML syntax error: {}", e.description()));
  }
}

template <class Known>
void TableReader::reject_unknown_keys(const Known& allowed) const {
  for (const auto& [k, v] : table_) {
    const std::string_view name = k.str();
    if (std::find(allowed.begin(), allowed.end(), name) != allowed.end()) continue;
    std::string known;
    for (const auto& a : allowed) known += (known.empty() ? "" : ", ") + std::string(a);
    // The key's own source region is the best position for an unknown key.
    throw InputError(location_of_key(k, v, file_, key_path(key_segment(name))),
                     fmt::format("unknown key '{}' (known keys: {})", printable(name), known));
  }
}

TableReader::TableReader(const toml::table& table, std::string file, std::string path,
                         std::initializer_list<std::string_view> allowed)
    : table_(table), file_(std::move(file)), path_(std::move(path)) {
  reject_unknown_keys(allowed);
}

TableReader::TableReader(const toml::table& table, std::string file, std::string path,
                         const std::vector<std::string>& allowed)
    : table_(table), file_(std::move(file)), path_(std::move(path)) {
  reject_unknown_keys(allowed);
}

SourceLocation TableReader::location(std::string_view key) const {
  const toml::node* n = key.empty() ? nullptr : find(key);
  return location_of(n ? *n : static_cast<const toml::node&>(table_), file_, key_path(key));
}

std::string TableReader::key_path(std::string_view key) const {
  if (path_.empty()) return std::string(key);
  if (key.empty()) return path_;
  return path_ + "." + std::string(key);
}

const toml::node* TableReader::find(std::string_view key) const {
  return table_.get(key);
}

void TableReader::fail(const toml::node& at, std::string_view key, const std::string& msg) const {
  throw InputError(location_of(at, file_, key_path(key)), msg);
}

void TableReader::fail_here(std::string_view key, const std::string& msg) const {
  throw InputError(location_of(table_, file_, key_path(key)), msg);
}

void TableReader::missing(std::string_view key) const {
  fail_here(key, fmt::format("missing required key '{}'", key));
}

std::optional<std::string> TableReader::optional_string(std::string_view key) const {
  const auto* n = find(key);
  if (!n) return std::nullopt;
  if (!n->is_string()) {
    fail(*n, key, fmt::format("expected a string, got {}", node_type_name(*n)));
  }
  return std::string(n->as_string()->get());
}

std::string TableReader::string(std::string_view key) const {
  auto s = optional_string(key);
  if (!s) missing(key);
  return *s;
}

double expect_number(const toml::node& n, const std::string& file, const std::string& key) {
  if (n.is_integer()) return static_cast<double>(n.as_integer()->get());
  if (n.is_floating_point()) return n.as_floating_point()->get();
  throw InputError(location_of(n, file, key),
                   fmt::format("expected a number, got {}", node_type_name(n)));
}

double expect_finite_number(const toml::node& n, const std::string& file, const std::string& key) {
  const double v = expect_number(n, file, key);
  if (!std::isfinite(v)) {
    throw InputError(location_of(n, file, key), fmt::format("expected a finite number, got {}", v));
  }
  return v;
}

std::string expect_string(const toml::node& n, const std::string& file, const std::string& key) {
  if (!n.is_string()) {
    throw InputError(location_of(n, file, key),
                     fmt::format("expected a string, got {}", node_type_name(n)));
  }
  return std::string(n.as_string()->get());
}

const toml::array& expect_array(const toml::node& n, const std::string& file,
                                const std::string& key) {
  if (!n.is_array()) {
    throw InputError(location_of(n, file, key),
                     fmt::format("expected an array, got {}", node_type_name(n)));
  }
  return *n.as_array();
}

std::optional<double> TableReader::optional_finite_number(std::string_view key) const {
  const auto* n = find(key);
  if (!n) return std::nullopt;
  return expect_finite_number(*n, file_, key_path(key));
}

double TableReader::finite_number(std::string_view key) const {
  auto v = optional_finite_number(key);
  if (!v) missing(key);
  return *v;
}

std::optional<double> TableReader::optional_number(std::string_view key) const {
  const auto* n = find(key);
  if (!n) return std::nullopt;
  return expect_number(*n, file_, key_path(key));
}

double TableReader::number(std::string_view key) const {
  auto v = optional_number(key);
  if (!v) missing(key);
  return *v;
}

bool TableReader::boolean(std::string_view key, bool fallback) const {
  const auto* n = find(key);
  if (!n) return fallback;
  if (!n->is_boolean()) {
    fail(*n, key, fmt::format("expected a boolean, got {}", node_type_name(*n)));
  }
  return n->as_boolean()->get();
}

const toml::array* TableReader::optional_array(std::string_view key) const {
  const auto* n = find(key);
  if (!n) return nullptr;
  if (!n->is_array()) {
    fail(*n, key, fmt::format("expected an array, got {}", node_type_name(*n)));
  }
  return n->as_array();
}

const toml::array& TableReader::array(std::string_view key) const {
  const auto* a = optional_array(key);
  if (!a) missing(key);
  return *a;
}

const toml::table* TableReader::optional_subtable(std::string_view key) const {
  const auto* n = find(key);
  if (!n) return nullptr;
  if (!n->is_table()) {
    fail(*n, key, fmt::format("expected a table, got {}", node_type_name(*n)));
  }
  return n->as_table();
}

const toml::table& TableReader::subtable(std::string_view key) const {
  const auto* t = optional_subtable(key);
  if (!t) missing(key);
  return *t;
}

std::vector<std::string> TableReader::strings(std::string_view key) const {
  const auto* n = find(key);
  if (!n) return {};
  if (n->is_string()) return {std::string(n->as_string()->get())};
  if (!n->is_array()) {
    fail(*n, key,
         fmt::format("expected a string or an array of strings, got {}", node_type_name(*n)));
  }
  std::vector<std::string> out;
  std::size_t i = 0;
  for (const auto& e : *n->as_array()) {
    if (!e.is_string()) {
      throw InputError(location_of(e, file_, fmt::format("{}[{}]", key_path(key), i)),
                       fmt::format("expected a string, got {}", node_type_name(e)));
    }
    out.emplace_back(e.as_string()->get());
    ++i;
  }
  return out;
}

const toml::table& expect_table(const toml::node& n, const std::string& file,
                                const std::string& key) {
  if (!n.is_table()) {
    throw InputError(location_of(n, file, key),
                     fmt::format("expected a table, got {}", node_type_name(n)));
  }
  return *n.as_table();
}

}  // namespace fqcheck::io::reading
