#pragma once
// Internal helper of the io area, used by every TOML reader of fqcheck (criteria files, test plans,
// case files): strict reading of a TOML table (every key known, every value of the right type),
// errors as fqcheck::InputError with file:line:column and the dotted key.
//
// One wording for one mistake, whatever the file kind:
//   unknown key 'wing_sweep' (known keys: id, name, ...)    at the key itself
//   missing required key 'duration_s'                        at the enclosing table
//   expected a number, got a string                          at the value
//   expected a finite number, got nan                        (where NaN and inf are not values)
//   TOML syntax error: <toml++'s description>                at the error, no key
// One key-path style: dotted TOML keys, a key that is not bare quoted ("3.3.1.1"), elements of
// an array of tables by their id (element_path), other array elements by index ([0]).
#include <toml++/toml.h>

#include <cstddef>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "fqcheck/core/error.hpp"

namespace fqcheck::io::reading {

std::string_view node_type_name(const toml::node& n);
SourceLocation location_of(const toml::node& n, const std::string& file, std::string key);
// The position of a key as written (its own source region; the value's when toml++ has none).
SourceLocation location_of_key(const toml::key& k, const toml::node& value, const std::string& file,
                               std::string key);

// The TOML spelling of one key in a key path: bare when it is one (A-Z a-z 0-9 _ -), else
// quoted with TOML's escapes (3.3.1.1 -> "3.3.1.1", a control character as \u0001).
std::string key_segment(std::string_view key);

// Parses a whole TOML document; a syntax error is an InputError at its line:column, without a
// key, worded "TOML syntax error: ...".
toml::table parse_document(std::string_view text, const std::string& source_name);

class TableReader {
 public:
  // Rejects any key of `table` not in `allowed`.
  TableReader(const toml::table& table, std::string file, std::string path,
              std::initializer_list<std::string_view> allowed);
  // The same with a list made at run time (generated names, e.g. derivative keys).
  TableReader(const toml::table& table, std::string file, std::string path,
              const std::vector<std::string>& allowed);

  const toml::table& table() const { return table_; }
  const std::string& file() const { return file_; }
  std::string key_path(std::string_view key) const;  // requirement."3.3.1.1".limits
  const std::string& path() const { return path_; }  // the table's own key path
  // Where `key` is written (the table's position when it is absent), with its key path.
  SourceLocation location(std::string_view key = {}) const;

  const toml::node* find(std::string_view key) const;
  bool has(std::string_view key) const { return find(key) != nullptr; }

  std::string string(std::string_view key) const;
  std::optional<std::string> optional_string(std::string_view key) const;
  double number(std::string_view key) const;  // integer or float
  std::optional<double> optional_number(std::string_view key) const;
  // As number(), but NaN and +-inf are refused ("expected a finite number, got inf").
  double finite_number(std::string_view key) const;
  std::optional<double> optional_finite_number(std::string_view key) const;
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
  template <class Known>
  void reject_unknown_keys(const Known& allowed) const;

  const toml::table& table_;
  std::string file_;
  std::string path_;
};

// The key path of element `index` of the array of tables `array_key` (one style for every
// file kind: elements are named by their ids, not their positions):
//   condition.cruise          the element has a string `key_field` that is a bare TOML key
//   requirement."3.3.1.1"     the id needs quoting (dots, spaces)
//   condition[2]              no usable id (missing, not a string, empty)
std::string element_path(std::string_view array_key, const toml::table& element, std::size_t index,
                         std::string_view key_field = "id");
// The same, by position also when the id fails `usable_id` (an id that must pass a check, e.g.
// io::is_safe_id, is not used in the path of its own error): "test_plan[3].id".
std::string element_path(std::string_view array_key, const toml::table& element, std::size_t index,
                         std::string_view key_field, bool (*usable_id)(std::string_view));

// A node that must be a table (an element of an array of tables, an inline table).
const toml::table& expect_table(const toml::node& n, const std::string& file,
                                const std::string& key);
double expect_number(const toml::node& n, const std::string& file, const std::string& key);
double expect_finite_number(const toml::node& n, const std::string& file, const std::string& key);
std::string expect_string(const toml::node& n, const std::string& file, const std::string& key);
const toml::array& expect_array(const toml::node& n, const std::string& file,
                                const std::string& key);

}  // namespace fqcheck::io::reading
