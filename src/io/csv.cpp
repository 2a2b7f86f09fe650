#include "fqcheck/io/csv.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstring>
#include <deque>
#include <fstream>
#include <istream>
#include <ostream>
#include <stdexcept>
#include <system_error>
#include <unordered_map>
#include <unordered_set>
#include <utility>

#include "fqcheck/core/error.hpp"
#include "fqcheck/core/units.hpp"

namespace fqcheck::io {
namespace {

constexpr std::size_t kChunkBytes = std::size_t{1} << 20;

struct Token {
  std::string_view token;
  std::string_view unit;
};
// Longest tokens first so that "p_deg_s" is (p, deg/s), not (p_deg, s).
constexpr std::array<Token, 14> kTokens{{
    {"ft_s2", "ft/s^2"},
    {"deg_s", "deg/s"},
    {"rad_s", "rad/s"},
    {"m_s2", "m/s^2"},
    {"ft_s", "ft/s"},
    {"deg", "deg"},
    {"rad", "rad"},
    {"min", "min"},
    {"m_s", "m/s"},
    {"pct", "%"},
    {"ms", "ms"},
    {"kt", "kt"},
    {"g", "g"},
    {"s", "s"},
}};

bool is_blank(char c) {
  return c == ' ' || c == '\t';
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_blank(s.back())) s.remove_suffix(1);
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

bool is_missing_token(std::string_view s) {
  static constexpr std::array<std::string_view, 10> kMissing{"",    "NaN", "nan", "NAN",  "NA",
                                                             "N/A", "na",  "n/a", "null", "NULL"};
  return std::find(kMissing.begin(), kMissing.end(), s) != kMissing.end();
}

enum class NumberParse { ok, missing, not_a_number, infinite };

NumberParse parse_number(std::string_view s, double& out) {
  if (s.empty()) {
    out = std::numeric_limits<double>::quiet_NaN();
    return NumberParse::missing;
  }
  const char* first = s.data();
  const char* last = s.data() + s.size();
  if (*first == '+' && s.size() > 1 && first[1] != '-' && first[1] != '+') ++first;
  auto [ptr, ec] = std::from_chars(first, last, out);
  if (ec == std::errc() && ptr == last) {
    if (std::isnan(out)) return NumberParse::missing;
    if (std::isinf(out)) return NumberParse::infinite;
    return NumberParse::ok;
  }
  if (ec == std::errc::result_out_of_range && ptr == last) return NumberParse::infinite;
  if (is_missing_token(s)) {
    out = std::numeric_limits<double>::quiet_NaN();
    return NumberParse::missing;
  }
  return NumberParse::not_a_number;
}

// Reads the stream in chunks and hands out one line at a time (without the line end).
class LineReader {
 public:
  LineReader(std::istream& in, std::size_t max_line, const std::string& source)
      : in_(in),
        max_line_(max_line),
        source_(source),
        capacity_(kChunkBytes + max_line + 1),
        buf_(std::min<std::size_t>(capacity_, 64 * 1024)) {}

  bool next(std::string_view& line) {
    for (;;) {
      const char* begin = buf_.data() + pos_;
      const std::size_t avail = end_ - pos_;
      const void* nl = avail ? std::memchr(begin, '\n', avail) : nullptr;
      if (nl != nullptr) {
        const auto len = static_cast<std::size_t>(static_cast<const char*>(nl) - begin);
        ++line_no_;
        check_length(len);
        line = std::string_view(begin, len);
        pos_ += len + 1;
        consumed_ += len + 1;
        strip_cr(line);
        return true;
      }
      if (eof_) {
        if (avail == 0) return false;
        ++line_no_;
        check_length(avail);
        line = std::string_view(begin, avail);
        pos_ = end_;
        consumed_ += avail;
        strip_cr(line);
        return true;
      }
      if (avail > max_line_) {
        ++line_no_;
        check_length(avail);
      }
      if (pos_ > 0) {
        std::memmove(buf_.data(), begin, avail);
        pos_ = 0;
        end_ = avail;
      }
      if (end_ == buf_.size()) {
        // A line longer than the buffer: grow (start small, so that small inputs stay cheap),
        // up to one chunk plus the line cap.
        buf_.resize(std::min(capacity_, 2 * buf_.size()));
      }
      in_.read(buf_.data() + end_, static_cast<std::streamsize>(buf_.size() - end_));
      const auto got = static_cast<std::size_t>(in_.gcount());
      end_ += got;
      if (got == 0 || !in_) eof_ = true;
    }
  }

  long line_number() const noexcept { return line_no_; }
  std::size_t consumed_bytes() const noexcept { return consumed_; }

 private:
  void check_length(std::size_t len) const {
    if (len > max_line_) {
      throw InputError({source_, line_no_, static_cast<long>(max_line_) + 1, ""},
                       fmt::format("line longer than {} bytes (not a CSV text file?)", max_line_));
    }
  }
  void strip_cr(std::string_view& line) const {
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  }

  std::istream& in_;
  std::size_t max_line_;
  const std::string& source_;
  std::size_t capacity_;
  std::vector<char> buf_;
  std::size_t pos_ = 0;
  std::size_t end_ = 0;
  bool eof_ = false;
  long line_no_ = 0;
  std::size_t consumed_ = 0;
};

struct Field {
  std::string_view text;  // trimmed, unquoted
  long column = 0;        // 1-based byte column of the field start
  bool quoted = false;
};

class Parser {
 public:
  Parser(std::istream& in, const CsvReadOptions& options)
      : options_(options),
        source_(options.source_name.empty() ? std::string("<stream>") : options.source_name),
        reader_(in, options.max_line_bytes == 0 ? 1 : options.max_line_bytes, source_) {}

  CsvTable run();

 private:
  [[noreturn]] void fail(long line, long column, std::string key, const std::string& msg) const {
    throw InputError({source_, line, column, std::move(key)}, msg);
  }

  // First control character (other than TAB) in the line, as a rejection.
  void check_binary(std::string_view line, long line_no) const {
    for (std::size_t i = 0; i < line.size(); ++i) {
      const auto c = static_cast<unsigned char>(line[i]);
      if (c < 0x20 && c != '\t') {
        if (c == 0) fail(line_no, long(i) + 1, "", "NUL byte: binary data, not a CSV text file");
        if (c == '\r') fail(line_no, long(i) + 1, "", "carriage return inside a line");
        fail(line_no, long(i) + 1, "",
             fmt::format("control character 0x{:02x}: binary data, not a CSV text file", c));
      }
    }
  }

  static bool is_comment_or_blank(std::string_view line) {
    auto t = trim(line);
    return t.empty() || t.front() == '#';
  }

  // Splits a line into fields; quoted fields may need unescaping into scratch storage.
  void split(std::string_view line, long line_no, std::vector<Field>& out) {
    out.clear();
    scratch_used_ = 0;
    std::size_t i = 0;
    const std::size_t n = line.size();
    for (;;) {
      std::size_t start = i;
      while (start < n && is_blank(line[start])) ++start;
      if (start < n && line[start] == '"') {
        std::size_t j = start + 1;
        bool escaped = false;
        for (;;) {
          if (j >= n) {
            fail(line_no, long(start) + 1, column_key(out.size()), "unterminated quoted field");
          }
          if (line[j] == '"') {
            if (j + 1 < n && line[j + 1] == '"') {
              escaped = true;
              j += 2;
              continue;
            }
            break;
          }
          ++j;
        }
        std::string_view inner = line.substr(start + 1, j - start - 1);
        if (escaped) inner = unescape(inner);
        std::size_t k = j + 1;
        while (k < n && is_blank(line[k])) ++k;
        if (k < n && line[k] != delimiter_) {
          fail(line_no, long(k) + 1, column_key(out.size()), "text after a closing quote");
        }
        out.push_back({inner, long(start) + 1, true});
        if (k >= n) return;
        i = k + 1;
        continue;
      }
      const void* d = std::memchr(line.data() + i, delimiter_, n - i);
      const std::size_t stop = d ? std::size_t(static_cast<const char*>(d) - line.data()) : n;
      out.push_back({trim(line.substr(i, stop - i)), long(i) + 1, false});
      if (d == nullptr) return;
      i = stop + 1;
    }
  }

  std::string_view unescape(std::string_view inner) {
    if (scratch_used_ == scratch_.size()) scratch_.emplace_back();
    auto& s = scratch_[scratch_used_++];
    s.clear();
    for (std::size_t i = 0; i < inner.size(); ++i) {
      s.push_back(inner[i]);
      if (inner[i] == '"') ++i;  // "" -> "
    }
    return s;
  }

  std::string column_key(std::size_t index) const {
    return index < table_.columns.size() ? table_.columns[index].header : std::string();
  }

  static char detect_delimiter(std::string_view header) {
    std::array<std::pair<char, int>, 3> counts{{{'\t', 0}, {';', 0}, {',', 0}}};
    bool quoted = false;
    for (char c : header) {
      if (c == '"') quoted = !quoted;
      if (quoted) continue;
      for (auto& [d, k] : counts) {
        if (c == d) ++k;
      }
    }
    auto best = counts[0];
    for (const auto& c : counts) {
      if (c.second > best.second) best = c;
    }
    return best.second > 0 ? best.first : ',';
  }

  void parse_header(std::string_view line, long line_no);
  bool try_unit_row(const std::vector<Field>& fields, long line_no);
  void parse_data_row(std::string_view line, long line_no);
  void reserve_columns(std::size_t first_line_bytes);

  const CsvReadOptions& options_;
  std::string source_;
  LineReader reader_;
  CsvTable table_;
  char delimiter_ = ',';
  bool trailing_empty_column_ = false;
  std::vector<Field> fields_;
  std::deque<std::string> scratch_;  // deque: growing it keeps earlier views valid
  std::size_t scratch_used_ = 0;
  bool have_time_ = false;
  double last_time_ = 0.0;
  long last_time_line_ = 0;
};

void Parser::parse_header(std::string_view line, long line_no) {
  check_binary(line, line_no);
  delimiter_ = detect_delimiter(line);
  table_.delimiter = delimiter_;
  table_.header_line = line_no;
  split(line, line_no, fields_);
  if (fields_.size() > 1 && fields_.back().text.empty() && !fields_.back().quoted) {
    trailing_empty_column_ = true;  // "a,b," exports: a trailing delimiter on every line
    fields_.pop_back();
  }
  // Names seen so far -> column index: the duplicate check is linear in the column count.
  std::unordered_map<std::string, std::size_t> seen;
  seen.reserve(fields_.size());
  table_.columns.reserve(fields_.size());
  for (std::size_t k = 0; k < fields_.size(); ++k) {
    const auto& f = fields_[k];
    CsvColumn col;
    col.header = std::string(f.text);
    col.header_column = f.column;
    std::string_view name = f.text;
    // 1. brackets: "beta [deg]"
    if (!name.empty() && name.back() == ']') {
      const auto open = name.rfind('[');
      if (open == std::string_view::npos) {
        fail(line_no, f.column, col.header, "']' without '[' in a column name");
      }
      const auto spelled = trim(name.substr(open + 1, name.size() - open - 2));
      auto unit = normalise_header_unit(spelled);
      if (!unit) {
        fail(line_no, f.column + long(open) + 1, col.header,
             fmt::format("unknown unit '{}'", spelled));
      }
      col.unit = *unit;
      col.unit_given = true;
      name = trim(name.substr(0, open));
    } else {
      // 3. suffix tokens: "p_deg_s" (resolved after a possible unit row, see try_unit_row)
      for (const auto& t : kTokens) {
        if (name.size() > t.token.size() + 1 && name.ends_with(t.token) &&
            name[name.size() - t.token.size() - 1] == '_') {
          col.unit = std::string(t.unit);
          col.unit_given = true;
          name = name.substr(0, name.size() - t.token.size() - 1);
          break;
        }
      }
    }
    if (name.empty()) fail(line_no, f.column, col.header, "empty column name");
    col.name = std::string(name);
    const auto [it, inserted] = seen.try_emplace(col.name, table_.columns.size());
    if (!inserted) {
      const auto& other = table_.columns[it->second];
      fail(line_no, f.column, col.header,
           fmt::format("duplicate column name '{}' (also '{}')", col.name, other.header));
    }
    table_.columns.push_back(std::move(col));
  }
  for (std::size_t k = 0; k < table_.columns.size(); ++k) {
    bool is_time = false;
    for (const auto& n : options_.time_column_names)
      is_time = is_time || iequals(table_.columns[k].name, n);
    if (!is_time) continue;
    if (table_.time_column) {
      const auto& first_time = table_.columns[*table_.time_column];
      fail(line_no, table_.columns[k].header_column, table_.columns[k].header,
           fmt::format("a second time column (first: '{}')", first_time.header));
    }
    table_.time_column = k;
  }
}

bool Parser::try_unit_row(const std::vector<Field>& fields, long line_no) {
  bool any_text = false;
  for (const auto& f : fields) {
    double v = 0.0;
    const auto r = parse_number(f.text, v);
    if (r == NumberParse::ok || r == NumberParse::infinite) return false;
    if (r == NumberParse::not_a_number) any_text = true;
  }
  if (!any_text) return false;
  std::size_t n = fields.size();
  if (trailing_empty_column_ && n == table_.columns.size() + 1 && fields.back().text.empty()) --n;
  if (n != table_.columns.size()) {
    fail(line_no, fields.back().column, "",
         fmt::format("unit row has {} fields, the header has {}", n, table_.columns.size()));
  }
  for (std::size_t k = 0; k < n; ++k) {
    auto& col = table_.columns[k];
    const auto text = fields[k].text;
    if (text.empty()) continue;
    auto unit = normalise_header_unit(text);
    if (!unit) fail(line_no, fields[k].column, col.header, fmt::format("unknown unit '{}'", text));
    // The unit row is explicit: a suffix that looked like a unit is part of the name.
    if (col.unit_given && col.header != col.name && col.header.find('[') == std::string::npos) {
      col.name = col.header;
    }
    col.unit = *unit;
    col.unit_given = true;
  }
  // The first column whose (possibly renamed) name an earlier column already has.
  std::unordered_set<std::string_view> names;
  names.reserve(table_.columns.size());
  for (const auto& col : table_.columns) {
    if (!names.insert(col.name).second) {
      fail(table_.header_line, col.header_column, col.header,
           fmt::format("duplicate column name '{}'", col.name));
    }
  }
  table_.unit_row = true;
  return true;
}

void Parser::reserve_columns(std::size_t first_line_bytes) {
  if (options_.size_hint_bytes == 0) return;
  const std::size_t done = reader_.consumed_bytes();
  if (options_.size_hint_bytes <= done) return;
  const std::size_t rows =
      (options_.size_hint_bytes - done) / std::max<std::size_t>(first_line_bytes + 1, 2) + 16;
  const std::size_t capped = std::min(rows + rows / 20, options_.size_hint_bytes / 2 + 16);
  for (auto& c : table_.columns) c.values.reserve(capped);
}

void Parser::parse_data_row(std::string_view line, long line_no) {
  split(line, line_no, fields_);
  const std::size_t ncol = table_.columns.size();
  std::size_t n = fields_.size();
  if (trailing_empty_column_ && n == ncol + 1 && fields_.back().text.empty()) --n;
  if (n < ncol) {
    check_binary(line, line_no);
    fail(line_no, long(line.size()) + 1, table_.columns[n].header,
         fmt::format("truncated row: {} fields, the header has {} (missing '{}')", n, ncol,
                     table_.columns[n].header));
  }
  if (n > ncol) {
    check_binary(line, line_no);
    fail(line_no, fields_[ncol].column, "",
         fmt::format("row has {} fields, the header has {}", n, ncol));
  }
  for (std::size_t k = 0; k < ncol; ++k) {
    auto& col = table_.columns[k];
    const auto& f = fields_[k];
    double v = 0.0;
    switch (parse_number(f.quoted ? trim(f.text) : f.text, v)) {
      case NumberParse::ok:
        break;
      case NumberParse::missing:
        if (col.missing_count++ == 0) col.first_missing_line = line_no;
        break;
      case NumberParse::infinite:
        fail(line_no, f.column, col.header,
             fmt::format("'{}' is infinite or out of range", f.text));
      case NumberParse::not_a_number:
        check_binary(line, line_no);
        fail(line_no, f.column, col.header, fmt::format("'{}' is not a number", f.text));
    }
    if (table_.time_column && *table_.time_column == k) {
      if (std::isnan(v)) fail(line_no, f.column, col.header, "missing time value");
      if (have_time_ && !(v > last_time_)) {
        fail(line_no, f.column, col.header,
             v == last_time_
                 ? fmt::format("duplicate time {} (same as line {})", f.text, last_time_line_)
                 : fmt::format("time decreases from {} (line {}) to {}", last_time_,
                               last_time_line_, f.text));
      }
      have_time_ = true;
      last_time_ = v;
      last_time_line_ = line_no;
    }
    col.values.push_back(v);
  }
}

CsvTable Parser::run() {
  table_.source = source_;
  std::string_view line;
  bool first = true;
  // Preamble and header.
  for (;;) {
    if (!reader_.next(line)) {
      fail(std::max(1L, reader_.line_number()), 1, "",
           first ? "empty file" : "no header row (only comments)");
    }
    if (first && line.size() >= 3 && std::memcmp(line.data(), "\xEF\xBB\xBF", 3) == 0) {
      line.remove_prefix(3);
    }
    first = false;
    if (is_comment_or_blank(line)) {
      check_binary(line, reader_.line_number());
      auto t = trim(line);
      if (!t.empty()) table_.comments.emplace_back(trim(t.substr(1)));
      continue;
    }
    parse_header(line, reader_.line_number());
    break;
  }
  // Optional unit row, then data.
  bool checked_unit_row = false;
  while (reader_.next(line)) {
    const long line_no = reader_.line_number();
    if (is_comment_or_blank(line)) {
      check_binary(line, line_no);
      continue;
    }
    if (!checked_unit_row) {
      checked_unit_row = true;
      check_binary(line, line_no);
      split(line, line_no, fields_);
      if (try_unit_row(fields_, line_no)) continue;
    }
    if (table_.first_data_line == 0) {
      table_.first_data_line = line_no;
      reserve_columns(line.size());
    }
    parse_data_row(line, line_no);
  }
  table_.last_line = reader_.line_number();
  if (table_.first_data_line == 0) {
    fail(table_.last_line, 1, "", "no data rows after the header");
  }
  for (auto& c : table_.columns) {
    if (c.values.capacity() > c.values.size() + c.values.size() / 4 + 64) c.values.shrink_to_fit();
  }
  return std::move(table_);
}

std::string escape_metadata(std::string_view s) {
  std::string out;
  for (char c : s) {
    if (c == '\\') {
      out += "\\\\";
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else {
      out += c;
    }
  }
  return out;
}

std::string unescape_metadata(std::string_view s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '\\' && i + 1 < s.size()) {
      const char c = s[++i];
      out += c == 'n' ? '\n' : c == 'r' ? '\r' : c;
    } else {
      out += s[i];
    }
  }
  return out;
}

constexpr std::string_view kMagic = "fqcheck trace v1";

std::string quote_if_needed(const std::string& s) {
  if (s.find_first_of(",;\t\"") == std::string::npos && trim(s) == s && !s.empty() &&
      s.front() != '#') {
    return s;
  }
  std::string out = "\"";
  for (char c : s) {
    out += c;
    if (c == '"') out += '"';
  }
  return out + "\"";
}

// The header text of a channel as a CSV parser returns it (before quoting).
std::string header_text_for(const Channel& c) {
  if (c.unit.empty()) {
    // A bare name that happens to end in a token would read back with a unit: use "[]".
    for (const auto& t : kTokens) {
      if (c.name.size() > t.token.size() + 1 && c.name.ends_with(t.token) &&
          c.name[c.name.size() - t.token.size() - 1] == '_') {
        return c.name + " []";
      }
    }
    if (!c.name.empty() && c.name.back() == ']') return c.name + " []";
    return c.name;
  }
  if (auto tok = suffix_token_for_unit(c.unit); tok && c.name.back() != ']') {
    return c.name + "_" + *tok;
  }
  return c.name + " [" + c.unit + "]";
}

void append_number(std::string& out, double v) {
  if (std::isnan(v)) {
    out += "NaN";
    return;
  }
  char buf[32];
  auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, ptr);
}

}  // namespace

const CsvColumn* CsvTable::find(std::string_view name) const noexcept {
  for (const auto& c : columns) {
    if (c.name == name) return &c;
  }
  for (const auto& c : columns) {
    if (c.header == name) return &c;
  }
  return nullptr;
}

std::optional<std::string> unit_from_suffix_token(std::string_view token) {
  for (const auto& t : kTokens) {
    if (t.token == token) return std::string(t.unit);
  }
  return std::nullopt;
}

std::optional<std::string> suffix_token_for_unit(std::string_view unit) {
  for (const auto& t : kTokens) {
    if (t.unit == unit) return std::string(t.token);
  }
  if (unit == "ft/s2") return std::string("ft_s2");
  if (unit == "m/s2") return std::string("m_s2");
  return std::nullopt;
}

std::optional<std::string> normalise_header_unit(std::string_view text) {
  text = trim(text);
  if (lookup_unit(text)) return std::string(text);
  if (auto u = unit_from_suffix_token(text)) return u;
  return std::nullopt;
}

CsvTable read_csv(std::istream& in, const CsvReadOptions& options) {
  Parser parser(in, options);
  return parser.run();
}

CsvTable read_csv_file(const std::filesystem::path& path, CsvReadOptions options) {
  if (options.source_name.empty()) options.source_name = path.string();
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError({options.source_name, 0, 0, ""}, "cannot open file");
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec && options.size_hint_bytes == 0) options.size_hint_bytes = size;
  return read_csv(in, options);
}

Trace table_to_trace(CsvTable table) {
  if (!table.time_column) {
    throw InputError({table.source, table.header_line, 1, "time"},
                     "no time column (expected a column named 'time' or 't', e.g. time_s)");
  }
  const std::size_t tk = *table.time_column;
  auto& tcol = table.columns[tk];
  std::map<std::string, std::string> metadata;
  if (!table.comments.empty() && table.comments.front() == kMagic) {
    for (std::size_t i = 1; i < table.comments.size(); ++i) {
      const auto& c = table.comments[i];
      const auto eq = c.find(" = ");
      if (eq == std::string::npos) continue;
      metadata[unescape_metadata(c.substr(0, eq))] = unescape_metadata(c.substr(eq + 3));
    }
  }
  double to_s = 1.0;
  if (tcol.unit_given) {
    const auto info = lookup_unit(tcol.unit);
    if (!info || info->dimension != Dimension::time) {
      throw InputError({table.source, table.header_line, tcol.header_column, tcol.header},
                       fmt::format("time column unit '{}' is not a time unit", tcol.unit));
    }
    to_s = info->to_canonical;
  } else {
    metadata["time_unit_assumed"] = "s";
  }
  std::vector<double> time = std::move(tcol.values);
  if (to_s != 1.0) {
    for (std::size_t i = 0; i < time.size(); ++i) {
      time[i] *= to_s;
      if (!std::isfinite(time[i]) || (i > 0 && !(time[i] > time[i - 1]))) {
        throw InputError({table.source, table.first_data_line, tcol.header_column, tcol.header},
                         fmt::format("time sample {} out of range or not increasing after "
                                     "conversion to s",
                                     i + 1));
      }
    }
  }
  std::vector<Channel> channels;
  channels.reserve(table.columns.size());
  for (std::size_t k = 0; k < table.columns.size(); ++k) {
    if (k == tk) continue;
    auto& c = table.columns[k];
    channels.push_back({std::move(c.name), std::move(c.unit), std::move(c.values)});
  }
  if (!metadata.contains("source")) metadata["source"] = table.source;
  return Trace(std::move(time), std::move(channels), std::move(metadata));
}

Trace read_trace_csv(std::istream& in, const CsvReadOptions& options) {
  return table_to_trace(read_csv(in, options));
}

Trace read_trace_csv_file(const std::filesystem::path& path, CsvReadOptions options) {
  return table_to_trace(read_csv_file(path, std::move(options)));
}

std::vector<std::string> trace_csv_headers(const Trace& trace) {
  std::vector<std::string> out{"time_s"};
  out.reserve(trace.channels().size() + 1);
  for (const auto& c : trace.channels()) out.push_back(header_text_for(c));
  return out;
}

void write_trace_csv(const Trace& trace, std::ostream& out, const CsvWriteOptions& options) {
  std::string buf;
  buf.reserve(kChunkBytes + 4096);
  if (options.metadata_comments) {
    buf += "# ";
    buf += kMagic;
    buf += '\n';
    std::map<std::string, std::string> metadata = trace.metadata();
    for (const auto& [key, value] : options.extra_metadata) metadata[key] = value;
    for (const auto& [key, value] : metadata) {
      buf += "# " + escape_metadata(key) + " = " + escape_metadata(value) + "\n";
    }
  }
  const auto headers = trace_csv_headers(trace);
  for (std::size_t k = 0; k < headers.size(); ++k) {
    if (k) buf += ',';
    buf += quote_if_needed(headers[k]);
  }
  buf += '\n';
  const auto& time = trace.time();
  for (std::size_t i = 0; i < time.size(); ++i) {
    auto check = [&](double v, std::string_view name) {
      if (std::isinf(v)) {
        throw std::invalid_argument(
            fmt::format("write_trace_csv: channel '{}' is infinite at sample {}", name, i));
      }
    };
    check(time[i], "time");
    append_number(buf, time[i]);
    for (const auto& c : trace.channels()) {
      check(c.values[i], c.name);
      buf += ',';
      append_number(buf, c.values[i]);
    }
    buf += '\n';
    if (buf.size() >= kChunkBytes) {
      out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
      buf.clear();
      if (!out) return;  // the caller checks the stream (a full disk)
    }
  }
  out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
}

}  // namespace fqcheck::io
