// The shared strict TOML reader (io/internal/toml_reader.hpp): key spellings and element paths
// (checked against toml++'s own parser of key paths), and one wording per mistake with the
// mistake's line:column.
#include <catch2/catch.hpp>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "fqcheck/io/atomic_file.hpp"
#include "fqcheck/io/internal/toml_reader.hpp"

using namespace fqcheck;
using namespace fqcheck::io::reading;

namespace {
toml::table parse(const std::string& text) {
  return toml::parse(std::string_view(text), std::string_view("t.toml"));
}

InputError error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e;
  }
  FAIL("no InputError");
  throw;  // unreachable
}
}  // namespace

TEST_CASE("key_segment spells a key as TOML does", "[io][toml_reader]") {
  struct Row {
    std::string key, spelling;
  };
  // TOML 1.0 "Keys": bare keys are A-Za-z0-9_- only; anything else is quoted, with \" \\ and
  // control characters as \uXXXX (basic strings).
  const Row rows[] = {
      {"cruise", "cruise"},
      {"C_n_beta", "C_n_beta"},
      {"aileron-step_20", "aileron-step_20"},
      {"3", "3"},
      {"3.3.1.1", "\"3.3.1.1\""},
      {"8785C-3.3.1.1", "\"8785C-3.3.1.1\""},
      {"a b", "\"a b\""},
      {"a\"b", "\"a\\\"b\""},
      {"a\\b", "\"a\\\\b\""},
      {std::string("a\x01z"), "\"a\\u0001z\""},
      {"", "\"\""},
  };
  for (const auto& r : rows) {
    CAPTURE(r.key);
    CHECK(key_segment(r.key) == r.spelling);
    // toml++ reads the spelling back as the one key.
    const auto t = parse(key_segment(r.key) + " = 1\n");
    REQUIRE(t.size() == 1);
    CHECK(t.begin()->first.str() == r.key);
  }
}

TEST_CASE("element_path names elements by id - by position without a usable id",
          "[io][toml_reader]") {
  struct Row {
    const char* what;
    std::string element;  // body of one [[condition]] table
    std::string key_field;
    bool safe_ids_only;
    std::string path;
  };
  const Row rows[] = {
      {"bare id", "id = \"cruise\"", "id", false, "condition.cruise"},
      {"id with dots", "id = \"3.3.1.1\"", "id", false, "condition.\"3.3.1.1\""},
      {"id with a space", "id = \"power approach\"", "id", false, "condition.\"power approach\""},
      {"id with a quote", "id = 'a\"b'", "id", false, "condition.\"a\\\"b\""},
      {"empty id", "id = \"\"", "id", false, "condition[2]"},
      {"no id", "name = \"x\"", "id", false, "condition[2]"},
      {"id not a string", "id = 7", "id", false, "condition[2]"},
      {"another key field", "requirement = \"3.3.2.4\"", "requirement", false,
       "condition.\"3.3.2.4\""},
      {"safe id required and given", "id = \"cruise-1\"", "id", true, "condition.cruise-1"},
      {"safe id required - dotted id", "id = \"a.b\"", "id", true, "condition[2]"},
      {"safe id required - reserved id", "id = \"README\"", "id", true, "condition[2]"},
  };
  for (const auto& r : rows) {
    CAPTURE(r.what);
    const auto t = parse(r.element + "\n");
    const std::string p = r.safe_ids_only ? element_path("condition", t, 2, r.key_field, is_safe_id)
                                          : element_path("condition", t, 2, r.key_field);
    CHECK(p == r.path);
    if (p.find('[') == std::string::npos) {
      // The path is a TOML key path that toml++ resolves: <path>.x = 1 makes condition -> id -> x.
      const auto doc = parse(p + ".x = 1\n");
      const auto* id = t.get_as<std::string>(r.key_field);
      REQUIRE(id);
      CHECK(doc["condition"][id->get()]["x"].value<int64_t>() == 1);
    }
  }
}

TEST_CASE("TableReader: one wording per mistake at the mistake's line and column",
          "[io][toml_reader]") {
  // Line and column of each value in the text below, counted by hand (1-based).
  const std::string text =
      "[t]\n"                // 1
      "text = \"a\"\n"       // 2  value at column 8
      "count = 3\n"          // 3  value at column 9
      "ratio = 0.5\n"        // 4  value at column 9
      "flag = true\n"        // 5  value at column 8
      "list = [1, \"x\"]\n"  // 6  value at column 8; "x" at column 12
      "big = inf\n"          // 7  value at column 7
      "odd = nan\n"          // 8  value at column 7
      "sub = { a = 1 }\n";   // 9  value at column 7
  const auto doc = parse(text);
  const auto& t = *doc["t"].as_table();
  const TableReader r(t, "t.toml", "top.t",
                      {"text", "count", "ratio", "flag", "list", "big", "odd", "sub", "absent"});
  struct Row {
    const char* what;
    std::function<void()> read;
    long line, column;
    std::string key, message;
  };
  const Row rows[] = {
      {"number from a string", [&] { (void)r.number("text"); }, 2, 8, "top.t.text",
       "expected a number, got a string"},
      {"string from an integer", [&] { (void)r.string("count"); }, 3, 9, "top.t.count",
       "expected a string, got an integer"},
      {"boolean from a float", [&] { (void)r.boolean("ratio", false); }, 4, 9, "top.t.ratio",
       "expected a boolean, got a float"},
      {"array from a boolean", [&] { (void)r.array("flag"); }, 5, 8, "top.t.flag",
       "expected an array, got a boolean"},
      {"table from an array", [&] { (void)r.subtable("list"); }, 6, 8, "top.t.list",
       "expected a table, got an array"},
      {"strings with a number", [&] { (void)r.strings("list"); }, 6, 9, "top.t.list[0]",
       "expected a string, got an integer"},
      {"finite number from inf", [&] { (void)r.finite_number("big"); }, 7, 7, "top.t.big",
       "expected a finite number, got inf"},
      {"finite number from nan", [&] { (void)r.optional_finite_number("odd"); }, 8, 7, "top.t.odd",
       "expected a finite number, got nan"},
      {"number from a table", [&] { (void)r.number("sub"); }, 9, 7, "top.t.sub",
       "expected a number, got a table"},
      {"missing key", [&] { (void)r.number("absent"); }, 1, 1, "top.t.absent",
       "missing required key 'absent'"},
      {"missing string", [&] { (void)r.string("absent"); }, 1, 1, "top.t.absent",
       "missing required key 'absent'"},
      {"missing table", [&] { (void)r.subtable("absent"); }, 1, 1, "top.t.absent",
       "missing required key 'absent'"},
  };
  for (const auto& row : rows) {
    CAPTURE(row.what);
    const auto e = error_of(row.read);
    CHECK(e.where().file == "t.toml");
    CHECK(e.where().line == row.line);
    CHECK(e.where().column == row.column);
    CHECK(e.where().key == row.key);
    CHECK(e.message() == row.message);
  }
  // What is accepted: integers as numbers, inf where a number may be infinite, defaults.
  CHECK(r.number("count") == 3.0);
  CHECK(r.finite_number("ratio") == 0.5);
  CHECK(std::isinf(r.number("big")));
  CHECK(r.boolean("flag", false));
  CHECK(r.boolean("absent", true));
  CHECK_FALSE(r.optional_number("absent"));
  CHECK(r.strings("text") == std::vector<std::string>{"a"});
  CHECK(r.location("count").line == 3);
  CHECK(r.location("count").key == "top.t.count");
  CHECK(r.location("absent").line == 1);
  CHECK(r.location().key == "top.t");
}

TEST_CASE("TableReader: unknown keys are refused at the key with the known keys",
          "[io][toml_reader]") {
  struct Row {
    const char* what;
    std::string text;
    std::string path;  // the table's path
    long line, column;
    std::string key, message;
  };
  const Row rows[] = {
      {"misspelt key", "a = 1\ncolour = 2\n", "t", 2, 1, "t.colour",
       "unknown key 'colour' (known keys: a, b)"},
      {"at the top level", "a = 1\n  colour = 2\n", "", 2, 3, "colour",
       "unknown key 'colour' (known keys: a, b)"},
      {"quoted key", "\"3.3.1.1\" = 1\n", "t", 1, 1, "t.\"3.3.1.1\"",
       "unknown key '3.3.1.1' (known keys: a, b)"},
      {"control character in the key", "\"a\\u0001\" = 1\n", "t", 1, 1, "t.\"a\\u0001\"",
       "unknown key 'a\\x01' (known keys: a, b)"},
  };
  for (const auto& row : rows) {
    CAPTURE(row.what);
    const auto doc = parse(row.text);
    for (int list = 0; list < 2; ++list) {
      const auto e = error_of([&] {
        if (list == 0) {
          TableReader(doc, "t.toml", row.path, {"a", "b"});
        } else {
          TableReader(doc, "t.toml", row.path, std::vector<std::string>{"a", "b"});
        }
      });
      CHECK(e.where().line == row.line);
      CHECK(e.where().column == row.column);
      CHECK(e.where().key == row.key);
      CHECK(e.message() == row.message);
    }
  }
  const auto ok = parse("a = 1\nb = 2\n");
  CHECK_NOTHROW(TableReader(ok, "t.toml", "", {"a", "b"}));
  CHECK_NOTHROW(TableReader(ok, "t.toml", "", std::vector<std::string>{"b", "a", "c"}));
}

TEST_CASE("parse_document: a syntax error at its line and column without a key",
          "[io][toml_reader]") {
  struct Row {
    std::string text;
    long line;
  };
  const Row rows[] = {{"a = 1\nb = \"open\n", 2}, {"a = 1\na = 2\n", 2}, {"[t\n", 1}};
  for (const auto& r : rows) {
    CAPTURE(r.text);
    const auto e = error_of([&] { (void)parse_document(r.text, "s.toml"); });
    CHECK(e.where().file == "s.toml");
    CHECK(e.where().line == r.line);
    CHECK(e.where().column >= 1);
    CHECK(e.where().key.empty());
    CHECK_THAT(e.message(), Catch::StartsWith("TOML syntax error: "));
  }
  CHECK(parse_document("a = 1\n", "s.toml")["a"].value<int64_t>() == 1);
}
