#pragma once
// Internal helper of the io area, used by every TOML reader of fqcheck (criteria files, test plans,
// case files): strict reading of a TOML table (every key known, every value of the right type),
// errors as fqcheck::InputError with file:line:column and the dotted key.
#include <toml++/toml.h>

#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "fqcheck/core/error.hpp"

namespace fqcheck::io::reading {

std::string_view node_type_name(const toml::node& n);
SourceLocation location_of(const toml::node& n, const std::string& file, std::string key);

class TableReader {
 public:
  // Rejects any key of `table` not in `allowed`.
  TableReader(const toml::table& table, std::string file, std::string path,
              std::initializer_list<std::string_view> allowed);

  const toml::table& table() const { return table_; }
  const std::string& file() const { return file_; }
  std::string key_path(std::string_view key) const;  // "requirement[2].limits"

  const toml::node* find(std::string_view key) const;
  bool has(std::string_view key) const { return find(key) != nullptr; }

  std::string string(std::string_view key) const;
  std::optional<std::string> optional_string(std::string_view key) const;
  double number(std::string_view key) const;  // integer or float
  std::optional<double> optional_number(std::string_view key) const;
  bool boolean(std::string_view key, bool fallback) const;
  const toml::array& array(std::string_view key) const;
  const toml::array* optional_array(std::string_view key) const;
  const toml::table& subtable(std::string_view key) const;
  const toml::table* optional_subtable(std::string_view key) const;
  // A string or an array of strings.
  std::vector<std::string> strings(std::string_view key) const;

  [[noreturn]] void fail(const toml::node& at, std::string_view key, const std::string& msg) const;
  [[noreturn]] void fail_here(std::string_view key, const std::string& msg) const;  // at table
  [[noreturn]] void missing(std::string_view key) const;

 private:
  const toml::table& table_;
  std::string file_;
  std::string path_;
};

// The key path of element `index` of the array of tables `array_key` (one style for every
// file kind: elements are named by their ids, not their positions):
//   condition.cruise          the element has a string `key_field` that is a bare TOML key
//   requirement."3.3.1.1"     the id needs quoting (dots, spaces)
//   condition[2]              no usable id (missing, not a string, empty)
std::string element_path(std::string_view array_key, const toml::table& element,
                         std::size_t index, std::string_view key_field = "id");

// A node that must be a table (an element of an array of tables, an inline table).
const toml::table& expect_table(const toml::node& n, const std::string& file,
                                const std::string& key);
double expect_number(const toml::node& n, const std::string& file, const std::string& key);

}  // namespace fqcheck::io::reading
