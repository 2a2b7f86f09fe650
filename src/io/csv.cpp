#include "fqcheck/io/csv.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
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

// Inlined into the field loop (with a few more callers the compiler stopped doing so by itself:
// 20 % more instructions per field, measured with callgrind on bench_csv's file).
[[gnu::always_inline]] inline bool is_blank(char c) {
  return c == ' ' || c == '\t';
}

[[gnu::always_inline]] inline std::string_view trim(std::string_view s) {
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

// Decimal comma: "1,25" -> 1.25. A field with a '.' that reads as a number ("1.234": a
// thousands separator or a decimal point?) is ambiguous; one that does not ("15.12.2026") is
// text.
enum class CommaParse { ok, missing, not_a_number, infinite, ambiguous_point };
static_assert(static_cast<int>(CommaParse::ok) == static_cast<int>(NumberParse::ok) &&
              static_cast<int>(CommaParse::missing) == static_cast<int>(NumberParse::missing) &&
              static_cast<int>(CommaParse::not_a_number) ==
                  static_cast<int>(NumberParse::not_a_number) &&
              static_cast<int>(CommaParse::infinite) == static_cast<int>(NumberParse::infinite));

CommaParse parse_number_decimal_comma(std::string_view s, double& out, std::string& scratch) {
  const auto as = [](NumberParse r) {
    switch (r) {
      case NumberParse::ok:
        return CommaParse::ok;
      case NumberParse::missing:
        return CommaParse::missing;
      case NumberParse::infinite:
        return CommaParse::infinite;
      case NumberParse::not_a_number:
        break;
    }
    return CommaParse::not_a_number;
  };
  if (s.find('.') != std::string_view::npos) {
    const auto r = parse_number(s, out);
    if (r == NumberParse::ok || r == NumberParse::infinite) {
      out = std::numeric_limits<double>::quiet_NaN();
      return CommaParse::ambiguous_point;
    }
    return as(r);
  }
  const auto comma = s.find(',');
  if (comma == std::string_view::npos) return as(parse_number(s, out));
  if (s.find(',', comma + 1) != std::string_view::npos) return CommaParse::not_a_number;
  scratch.assign(s);
  scratch[comma] = '.';
  return as(parse_number(scratch, out));
}

// "1,25", "-0,5e-3": a number once its one comma is a point.
bool looks_like_decimal_comma(std::string_view s) {
  const auto comma = s.find(',');
  if (comma == std::string_view::npos || s.find(',', comma + 1) != std::string_view::npos ||
      s.find('.') != std::string_view::npos) {
    return false;
  }
  std::string copy(s);
  copy[comma] = '.';
  double v = 0.0;
  return parse_number(copy, v) == NumberParse::ok;
}

// Time stamps (csv.hpp): whole seconds since the format's epoch (IRIG: the start of the year;
// ISO 8601: 1970-01-01T00:00:00Z, or the unnamed zone of zoneless stamps) and the fraction.
struct TimeStamp {
  std::int64_t whole_s = 0;
  double fraction_s = 0.0;  // [0, 1)
  bool zoned = false;       // ISO 8601: a zone was given
};

bool is_digit(char c) {
  return c >= '0' && c <= '9';
}

// Exactly `n` digits at `pos`; advances pos.
bool read_fixed_digits(std::string_view s, std::size_t& pos, std::size_t n, int& out) {
  if (pos + n > s.size()) return false;
  int v = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!is_digit(s[pos + i])) return false;
    v = v * 10 + (s[pos + i] - '0');
  }
  out = v;
  pos += n;
  return true;
}

bool expect_char(std::string_view s, std::size_t& pos, char c) {
  if (pos >= s.size() || s[pos] != c) return false;
  ++pos;
  return true;
}

// ".350" or ",350" at pos (optional): the fraction of a second; false when the separator has
// no digit after it. The first 15 digits count (1e-15 s); more are read and ignored.
bool read_fraction(std::string_view s, std::size_t& pos, double& out) {
  out = 0.0;
  if (pos >= s.size() || (s[pos] != '.' && s[pos] != ',')) return true;
  ++pos;
  const std::size_t start = pos;
  std::int64_t digits = 0;
  double scale = 1.0;
  while (pos < s.size() && is_digit(s[pos])) {
    if (pos - start < 15) {
      digits = digits * 10 + (s[pos] - '0');
      scale *= 10.0;
    }
    ++pos;
  }
  if (pos == start) return false;
  out = static_cast<double>(digits) / scale;  // both exact: the nearest double of the decimal
  return true;
}

// Hours, minutes, seconds and fraction "hh:mm:ss[.sss]" at pos.
bool read_clock(std::string_view s, std::size_t& pos, std::int64_t& seconds, double& fraction,
                std::string& why) {
  int h = 0, m = 0, sec = 0;
  if (!read_fixed_digits(s, pos, 2, h) || !expect_char(s, pos, ':') ||
      !read_fixed_digits(s, pos, 2, m) || !expect_char(s, pos, ':') ||
      !read_fixed_digits(s, pos, 2, sec)) {
    why = "expected hh:mm:ss after the date";
    return false;
  }
  if (!read_fraction(s, pos, fraction)) {
    why = "no digit after the decimal separator of the seconds";
    return false;
  }
  if (h > 23) why = fmt::format("hour {} is not 0-23", h);
  if (m > 59) why = fmt::format("minute {} is not 0-59", m);
  if (sec > 59) why = fmt::format("second {} is not 0-59", sec);
  if (!why.empty()) return false;
  seconds = std::int64_t{h} * 3600 + std::int64_t{m} * 60 + sec;
  return true;
}

// IRIG time of year "ddd:hh:mm:ss[.sss]".
bool parse_irig_stamp(std::string_view s, TimeStamp& out, std::string& why) {
  why.clear();
  std::size_t pos = 0;
  int day = 0;
  while (pos < s.size() && pos < 3 && is_digit(s[pos])) day = day * 10 + (s[pos++] - '0');
  if (pos == 0 || !expect_char(s, pos, ':')) {
    why = "expected ddd:hh:mm:ss.sss (day of year, hours, minutes, seconds)";
    return false;
  }
  std::int64_t clock = 0;
  if (!read_clock(s, pos, clock, out.fraction_s, why)) {
    if (why == "expected hh:mm:ss after the date") {
      why = "expected ddd:hh:mm:ss.sss (day of year, hours, minutes, seconds)";
    }
    return false;
  }
  if (pos != s.size()) {
    why = fmt::format("unexpected '{}' after the seconds", s.substr(pos));
    return false;
  }
  if (day < 1 || day > 366) {
    why = fmt::format("day of year {} is not 1-366", day);
    return false;
  }
  out.whole_s = std::int64_t{day - 1} * 86400 + clock;
  out.zoned = false;
  return true;
}

// Days from 1970-01-01 of a proleptic Gregorian date (H. Hinnant, "chrono-compatible low-level
// date algorithms", days_from_civil).
std::int64_t days_from_civil(int y, int m, int d) {
  y -= m <= 2 ? 1 : 0;
  const std::int64_t era = (y >= 0 ? y : y - 399) / 400;
  const auto yoe = static_cast<unsigned>(y - era * 400);
  const unsigned doy =
      (153 * static_cast<unsigned>(m > 2 ? m - 3 : m + 9) + 2) / 5 + static_cast<unsigned>(d) - 1;
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + static_cast<std::int64_t>(doe) - 719468;
}

int days_in_month(int y, int m) {
  static constexpr std::array<int, 12> kDays{31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  const bool leap = (y % 4 == 0 && y % 100 != 0) || y % 400 == 0;
  return m == 2 && leap ? 29 : kDays[static_cast<std::size_t>(m - 1)];
}

// ISO 8601 "yyyy-mm-ddThh:mm:ss[.sss][Z|+hh:mm|+hhmm|+hh]" ('T', 't' or one blank).
bool parse_iso8601_stamp(std::string_view s, TimeStamp& out, std::string& why) {
  why.clear();
  std::size_t pos = 0;
  int y = 0, mo = 0, d = 0;
  if (!read_fixed_digits(s, pos, 4, y) || !expect_char(s, pos, '-') ||
      !read_fixed_digits(s, pos, 2, mo) || !expect_char(s, pos, '-') ||
      !read_fixed_digits(s, pos, 2, d)) {
    why = "expected yyyy-mm-ddThh:mm:ss.sss";
    return false;
  }
  if (mo < 1 || mo > 12) {
    why = fmt::format("month {} is not 1-12", mo);
    return false;
  }
  if (d < 1 || d > days_in_month(y, mo)) {
    why = fmt::format("day {} is not 1-{} ({:04}-{:02})", d, days_in_month(y, mo), y, mo);
    return false;
  }
  if (pos >= s.size() || (s[pos] != 'T' && s[pos] != 't' && s[pos] != ' ')) {
    why = "expected 'T' and hh:mm:ss after the date";
    return false;
  }
  ++pos;
  std::int64_t clock = 0;
  if (!read_clock(s, pos, clock, out.fraction_s, why)) return false;
  std::int64_t offset_s = 0;
  out.zoned = false;
  if (pos < s.size()) {
    if (s[pos] == 'Z' || s[pos] == 'z') {
      ++pos;
      out.zoned = true;
    } else if (s[pos] == '+' || s[pos] == '-') {
      const int sign = s[pos] == '-' ? -1 : 1;
      ++pos;
      int zh = 0, zm = 0;
      if (!read_fixed_digits(s, pos, 2, zh)) {
        why = "expected a zone Z, +hh:mm, +hhmm or +hh";
        return false;
      }
      if (pos < s.size()) {
        (void)expect_char(s, pos, ':');
        if (!read_fixed_digits(s, pos, 2, zm)) {
          why = "expected a zone Z, +hh:mm, +hhmm or +hh";
          return false;
        }
      }
      if (zh > 23 || zm > 59) {
        why = fmt::format("zone offset {:02}:{:02} is out of range", zh, zm);
        return false;
      }
      offset_s = sign * (std::int64_t{zh} * 3600 + std::int64_t{zm} * 60);
      out.zoned = true;
    }
  }
  if (pos != s.size()) {
    why = fmt::format("unexpected '{}' after the time", s.substr(pos));
    return false;
  }
  out.whole_s = days_from_civil(y, mo, d) * 86400 + clock - offset_s;
  return true;
}

// The stamp format `s` was probably meant in (for messages), from its shape.
std::optional<CsvTimeFormat> stamp_shape(std::string_view s) {
  if (s.size() >= 5 && is_digit(s[0]) && is_digit(s[1]) && is_digit(s[2]) && is_digit(s[3]) &&
      s[4] == '-') {
    return CsvTimeFormat::iso8601;
  }
  const auto colon = s.find(':');
  if (colon != std::string_view::npos && colon > 0 && colon <= 3 &&
      std::all_of(s.begin(), s.begin() + static_cast<std::ptrdiff_t>(colon), is_digit)) {
    return CsvTimeFormat::irig;
  }
  return std::nullopt;
}

bool is_stamp(std::string_view s) {
  TimeStamp ts;
  std::string why;
  return parse_irig_stamp(s, ts, why) || parse_iso8601_stamp(s, ts, why);
}

std::string_view stamp_format_title(CsvTimeFormat f) {
  return f == CsvTimeFormat::irig ? "IRIG" : "ISO 8601";
}

// "'1,25' is not a number" and a hint.
std::string not_a_number_message(std::string_view text, char delimiter, char decimal) {
  std::string msg = fmt::format("'{}' is not a number", text);
  if (decimal == '.' && delimiter != ',' && looks_like_decimal_comma(text)) {
    msg += " (a decimal comma? give csv.decimal = \",\" in the trace description)";
  } else if (is_stamp(text)) {
    msg += fmt::format(" (an {} time stamp)", stamp_format_title(*stamp_shape(text)));
  }
  return msg;
}

constexpr std::size_t kKeptTextBytes = 64;

std::string kept_text(std::string_view text) {
  if (text.size() <= kKeptTextBytes) return std::string(text);
  return std::string(text.substr(0, kKeptTextBytes)) + "...";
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
        reader_(in, options.max_line_bytes == 0 ? 1 : options.max_line_bytes, source_),
        decimal_comma_(options.decimal_separator == ','),
        time_format_(options.time_format) {
    if (options.decimal_separator != '.' && options.decimal_separator != ',') {
      throw std::invalid_argument("CsvReadOptions::decimal_separator must be '.' or ','");
    }
  }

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
  template <bool kDecimalComma>
  void parse_data_row(std::string_view line, long line_no);
  void reserve_columns(std::size_t first_line_bytes);
  // The time of a row: numbers inline, anything else (the first row, time stamps, errors) in
  // time_value_general.
  template <bool kDecimalComma>
  double time_value(std::string_view text, const Field& f, std::string_view line, long line_no,
                    const CsvColumn& col) {
    double v = 0.0;
    if (time_format_ == CsvTimeFormat::number &&
        number_in<kDecimalComma>(text, v) == CommaParse::ok) {
      return v;
    }
    return time_value_general(text, f, line, line_no, col);
  }
  double time_value_general(std::string_view text, const Field& f, std::string_view line,
                            long line_no, const CsvColumn& col);
  void check_time_order(double v, const Field& f, long line_no, const CsvColumn& col) {
    if (have_time_ && !(v > last_time_)) fail_time_order(v, f, line_no, col);
    have_time_ = true;
    last_time_ = v;
    last_time_line_ = line_no;
  }
  [[noreturn]] void fail_time_order(double v, const Field& f, long line_no,
                                    const CsvColumn& col) const;

  // A number in this file's decimal convention (see CommaParse for the comma).
  template <bool kDecimalComma>
  CommaParse number_in(std::string_view text, double& v) {
    if constexpr (kDecimalComma) {
      return parse_number_decimal_comma(text, v, comma_scratch_);
    } else {
      return static_cast<CommaParse>(parse_number(text, v));  // the same enumerators
    }
  }
  CommaParse number(std::string_view text, double& v) {
    return decimal_comma_ ? number_in<true>(text, v) : number_in<false>(text, v);
  }
  [[noreturn]] void fail_ambiguous_point(long line_no, const Field& f, const CsvColumn& col) const {
    fail(line_no, f.column, col.header,
         fmt::format("'{}' has a '.' in a file read with decimal comma (csv.decimal = \",\"): "
                     "a thousands separator or a decimal point? Ambiguous: not read",
                     f.text));
  }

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
  bool decimal_comma_ = false;
  std::string comma_scratch_;
  CsvTimeFormat time_format_ = CsvTimeFormat::automatic;  // decided on the first row
  std::size_t time_index_ = std::numeric_limits<std::size_t>::max();
  TimeStamp time_origin_;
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
  if (decimal_comma_ && delimiter_ == ',') {
    fail(line_no, 1, "",
         "decimal comma (csv.decimal = \",\") with ',' between the fields is ambiguous: such a "
         "file needs ';' or TAB as its delimiter");
  }
  table_.decimal_separator = options_.decimal_separator;
  for (std::size_t k = 0; k < table_.columns.size(); ++k) {
    bool is_time = false;
    for (const auto& n : options_.time_column_names) {
      is_time =
          is_time || iequals(table_.columns[k].name, n) || iequals(table_.columns[k].header, n);
    }
    if (!is_time) continue;
    if (table_.time_column) {
      const auto& first_time = table_.columns[*table_.time_column];
      fail(line_no, table_.columns[k].header_column, table_.columns[k].header,
           fmt::format("a second time column (first: '{}')", first_time.header));
    }
    table_.time_column = k;
    time_index_ = k;
    if (time_format_ != CsvTimeFormat::automatic) table_.time_format = time_format_;
  }
}

bool Parser::try_unit_row(const std::vector<Field>& fields, long line_no) {
  bool any_text = false;
  for (const auto& f : fields) {
    double v = 0.0;
    const auto r = number(f.text, v);
    if (r == CommaParse::ok || r == CommaParse::infinite || r == CommaParse::ambiguous_point) {
      return false;
    }
    if (r == CommaParse::not_a_number) {
      if (is_stamp(f.text)) return false;  // data: a time column of stamps
      any_text = true;
    }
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

template <bool kDecimalComma>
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
  bool text_in_row = false;
  for (std::size_t k = 0; k < ncol; ++k) {
    auto& col = table_.columns[k];
    const auto& f = fields_[k];
    const std::string_view text = f.quoted ? trim(f.text) : f.text;
    double v = 0.0;
    if (k == time_index_) {
      v = time_value<kDecimalComma>(text, f, line, line_no, col);
      check_time_order(v, f, line_no, col);
      col.values.push_back(v);
      continue;
    }
    if (col.text) {  // a text column: not read
      v = std::numeric_limits<double>::quiet_NaN();
      if (!text.empty()) {
        text_in_row = true;
        if (!is_missing_token(text)) ++col.text_count;
      }
      col.values.push_back(v);
      continue;
    }
    switch (number_in<kDecimalComma>(text, v)) {
      case CommaParse::ok:
        break;
      case CommaParse::missing:
        if (col.missing_count++ == 0) col.first_missing_line = line_no;
        break;
      case CommaParse::infinite:
        fail(line_no, f.column, col.header,
             fmt::format("'{}' is infinite or out of range", f.text));
      case CommaParse::ambiguous_point:
        fail_ambiguous_point(line_no, f, col);
      case CommaParse::not_a_number:
        // Kept for whoever needs the column as numbers (text_field_error); the first
        // non-missing field decides whether the column is text.
        check_binary(line, line_no);
        if (col.text_count++ == 0) {
          col.first_text_line = line_no;
          col.first_text_column = f.column;
          col.first_text = kept_text(f.text);
        }
        if (col.missing_count == col.values.size()) col.text = true;
        v = std::numeric_limits<double>::quiet_NaN();
        break;
    }
    col.values.push_back(v);
  }
  if (text_in_row) check_binary(line, line_no);
}

double Parser::time_value_general(std::string_view text, const Field& f, std::string_view line,
                                  long line_no, const CsvColumn& col) {
  if (time_format_ == CsvTimeFormat::automatic) {
    // The first time field decides: a number, else an IRIG stamp, else an ISO 8601 stamp.
    double v = 0.0;
    TimeStamp ts;
    std::string why;
    const auto r = number(text, v);
    if (r == CommaParse::ok || r == CommaParse::infinite || r == CommaParse::ambiguous_point ||
        r == CommaParse::missing) {
      time_format_ = CsvTimeFormat::number;
    } else if (parse_irig_stamp(text, ts, why)) {
      time_format_ = CsvTimeFormat::irig;
    } else if (parse_iso8601_stamp(text, ts, why)) {
      time_format_ = CsvTimeFormat::iso8601;
    } else {
      check_binary(line, line_no);
      const auto shape = stamp_shape(text);
      if (shape) {
        const bool irig = *shape == CsvTimeFormat::irig;
        (void)(irig ? parse_irig_stamp(text, ts, why) : parse_iso8601_stamp(text, ts, why));
        fail(line_no, f.column, col.header,
             fmt::format("'{}' is not an {} time stamp: {}", f.text, stamp_format_title(*shape),
                         why));
      }
      fail(line_no, f.column, col.header,
           fmt::format("{}; time must be numbers, IRIG time stamps (ddd:hh:mm:ss.sss) or ISO "
                       "8601 date-times (yyyy-mm-ddThh:mm:ss.sssZ)",
                       not_a_number_message(f.text, delimiter_, options_.decimal_separator)));
    }
    table_.time_format = time_format_;
  }
  if (time_format_ == CsvTimeFormat::number) {
    double v = 0.0;
    switch (number(text, v)) {
      case CommaParse::ok:
        return v;
      case CommaParse::missing:
        fail(line_no, f.column, col.header, "missing time value");
      case CommaParse::infinite:
        fail(line_no, f.column, col.header,
             fmt::format("'{}' is infinite or out of range", f.text));
      case CommaParse::ambiguous_point:
        fail_ambiguous_point(line_no, f, col);
      case CommaParse::not_a_number:
        break;
    }
    check_binary(line, line_no);
    fail(line_no, f.column, col.header,
         not_a_number_message(f.text, delimiter_, options_.decimal_separator));
  }
  if (is_missing_token(text)) fail(line_no, f.column, col.header, "missing time value");
  TimeStamp ts;
  std::string why;
  const bool irig = time_format_ == CsvTimeFormat::irig;
  if (!(irig ? parse_irig_stamp(text, ts, why) : parse_iso8601_stamp(text, ts, why))) {
    check_binary(line, line_no);
    fail(line_no, f.column, col.header,
         fmt::format("'{}' is not an {} time stamp: {}", f.text, stamp_format_title(time_format_),
                     why));
  }
  if (table_.time_origin_line == 0) {
    time_origin_ = ts;
    table_.time_origin = kept_text(text);
    table_.time_origin_line = line_no;
  } else if (ts.zoned != time_origin_.zoned) {
    fail(line_no, f.column, col.header,
         fmt::format("'{}' has {} time zone, the first time stamp ('{}', line {}) {}", f.text,
                     ts.zoned ? "a" : "no", table_.time_origin, table_.time_origin_line,
                     time_origin_.zoned ? "has one" : "has none"));
  }
  // Exact: the whole seconds subtracted as integers, the fractions apart.
  return static_cast<double>(ts.whole_s - time_origin_.whole_s) +
         (ts.fraction_s - time_origin_.fraction_s);
}

void Parser::fail_time_order(double v, const Field& f, long line_no, const CsvColumn& col) const {
  if (v == last_time_) {
    fail(line_no, f.column, col.header,
         fmt::format("duplicate time {} (same as line {})", f.text, last_time_line_));
  }
  if (time_format_ == CsvTimeFormat::number) {
    fail(
        line_no, f.column, col.header,
        fmt::format("time decreases from {} (line {}) to {}", last_time_, last_time_line_, f.text));
  }
  fail(line_no, f.column, col.header,
       fmt::format("time decreases: '{}' is {} s before the time stamp of line {}{}", f.text,
                   last_time_ - v, last_time_line_,
                   time_format_ == CsvTimeFormat::irig
                       ? " (IRIG time has no year: a record across New Year cannot be read)"
                       : ""));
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
    if (decimal_comma_) {
      parse_data_row<true>(line, line_no);
    } else {
      parse_data_row<false>(line, line_no);
    }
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

std::string_view csv_time_format_name(CsvTimeFormat f) {
  switch (f) {
    case CsvTimeFormat::automatic:
      return "auto";
    case CsvTimeFormat::number:
      return "number";
    case CsvTimeFormat::irig:
      return "irig";
    case CsvTimeFormat::iso8601:
      return "iso8601";
  }
  return "auto";
}

std::optional<CsvTimeFormat> parse_csv_time_format(std::string_view name) {
  for (auto f : {CsvTimeFormat::automatic, CsvTimeFormat::number, CsvTimeFormat::irig,
                 CsvTimeFormat::iso8601}) {
    if (csv_time_format_name(f) == name) return f;
  }
  return std::nullopt;
}

InputError text_field_error(const CsvTable& table, const CsvColumn& column, std::string_view use) {
  std::string msg =
      not_a_number_message(column.first_text, table.delimiter, table.decimal_separator);
  if (column.text) {
    msg = fmt::format("column '{}' holds text, not numbers: {}", column.header, msg);
  }
  if (!use.empty()) msg += fmt::format(" ({})", use);
  return InputError({table.source, column.first_text_line, column.first_text_column, column.header},
                    msg);
}

bool text_is_decimal_comma(const CsvTable& table, const CsvColumn& column) {
  return column.holds_text() && table.decimal_separator == '.' && table.delimiter != ',' &&
         looks_like_decimal_comma(column.first_text);
}

std::map<std::string, std::string> csv_reading_notes(const CsvTable& table,
                                                     const std::vector<std::size_t>& skipped) {
  std::map<std::string, std::string> notes;
  std::string text;
  for (const auto k : skipped) {
    const auto& c = table.columns[k];
    if (!c.holds_text()) continue;
    text += text.empty() ? "" : "; ";
    text += c.text ? fmt::format("'{}' ('{}' at line {}, {} text field{})", c.header, c.first_text,
                                 c.first_text_line, c.text_count, c.text_count == 1 ? "" : "s")
                   : fmt::format("'{}' (numbers with text: '{}' at line {}, {} text field{})",
                                 c.header, c.first_text, c.first_text_line, c.text_count,
                                 c.text_count == 1 ? "" : "s");
  }
  if (!text.empty()) notes["text_columns"] = "text columns not read: " + text;
  if (table.time_column && table.time_format != CsvTimeFormat::number) {
    const auto& tc = table.columns[*table.time_column];
    notes["time_base"] = fmt::format(
        "time from {} time stamps ({}) in column '{}': 0 s at '{}' (line {}){}",
        stamp_format_title(table.time_format),
        table.time_format == CsvTimeFormat::irig ? "day of year:hh:mm:ss" : "date and time",
        tc.header, table.time_origin, table.time_origin_line,
        tc.unit_given && tc.unit != "s"
            ? fmt::format("; the header's unit '{}' does not apply to stamps", tc.unit)
            : std::string());
  }
  return notes;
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
  if (table.time_format != CsvTimeFormat::number) {
    // Time stamps: seconds from the first sample already.
  } else if (tcol.unit_given) {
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
  std::vector<std::size_t> skipped;
  for (std::size_t k = 0; k < table.columns.size(); ++k) {
    if (k == tk) continue;
    auto& c = table.columns[k];
    if (c.text && !text_is_decimal_comma(table, c)) {
      skipped.push_back(k);
      continue;
    }
    if (c.holds_text()) throw text_field_error(table, c, "");
    channels.push_back({std::move(c.name), std::move(c.unit), std::move(c.values)});
  }
  for (auto& [key, note] : csv_reading_notes(table, skipped)) metadata["note." + key] = note;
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
