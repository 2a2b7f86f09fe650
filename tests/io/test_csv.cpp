#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>
#include <streambuf>

#include "fqcheck/core/error.hpp"
#include "fqcheck/io/csv.hpp"

using namespace fqcheck;
using namespace fqcheck::io;

namespace {

CsvTable parse(const std::string& text) {
  std::istringstream in(text);
  CsvReadOptions o;
  o.source_name = "test.csv";
  return read_csv(in, o);
}

InputError parse_error(const std::string& text, CsvReadOptions o = {}) {
  std::istringstream in(text);
  if (o.source_name.empty()) o.source_name = "test.csv";
  try {
    (void)read_trace_csv(in, o);
  } catch (const InputError& e) {
    return e;
  }
  FAIL("no InputError for: " << text.substr(0, 80));
  throw std::logic_error("unreachable");
}

// An istream source that yields `size` bytes of 'x' without a newline, lazily.
class EndlessLine : public std::streambuf {
 public:
  explicit EndlessLine(std::size_t size) : left_(size), block_(64 * 1024, 'x') {}
  std::size_t produced = 0;

 protected:
  int_type underflow() override {
    if (left_ == 0) return traits_type::eof();
    const std::size_t n = std::min(left_, block_.size());
    left_ -= n;
    produced += n;
    setg(block_.data(), block_.data(), block_.data() + n);
    return traits_type::to_int_type(block_[0]);
  }

 private:
  std::size_t left_;
  std::string block_;
};

}  // namespace

TEST_CASE("csv: header variants give the same table", "[io][csv]") {
  // Each variant encodes time 0, 0.5 s; beta 1.25, -2 deg; p 3, 4.5 deg/s.
  const std::vector<std::pair<std::string, std::string>> variants{
      {"suffix", "time_s,beta_deg,p_deg_s\n0,1.25,3\n0.5,-2,4.5\n"},
      {"semicolon", "time_s;beta_deg;p_deg_s\n0;1.25;3\n0.5;-2;4.5\n"},
      {"tab", "time_s\tbeta_deg\tp_deg_s\n0\t1.25\t3\n0.5\t-2\t4.5\n"},
      {"unit row", "time,beta,p\ns,deg,deg/s\n0,1.25,3\n0.5,-2,4.5\n"},
      {"unit row tokens", "time;beta;p\ns;deg;deg_s\n0;1.25;3\n0.5;-2;4.5\n"},
      {"brackets", "time [s],beta [deg],p [deg/s]\n0,1.25,3\n0.5,-2,4.5\n"},
      {"quotes", "\"time_s\",\"beta_deg\",\"p [deg/s]\"\n\"0\",1.25,\" 3 \"\n0.5,\"-2\",4.5\n"},
      {"crlf", "time_s,beta_deg,p_deg_s\r\n0,1.25,3\r\n0.5,-2,4.5\r\n"},
      {"comments and blanks",
       "# recorded 2024\n\n# rig 3\ntime_s,beta_deg,p_deg_s\n0,1.25,3\n# mid "
       "comment\n\n0.5,-2,4.5"},
      {"bom", "\xEF\xBB\xBFtime_s,beta_deg,p_deg_s\n0,1.25,3\n0.5,-2,4.5\n"},
      {"blanks and plus", " time_s , beta_deg , p_deg_s \n 0 , +1.25 , 3\n0.5 ,-2, 4.5 \n"},
      {"trailing delimiter", "time_s,beta_deg,p_deg_s,\n0,1.25,3,\n0.5,-2,4.5,\n"},
      {"ms time", "time_ms,beta_deg,p_deg_s\n0,1.25,3\n500,-2,4.5\n"},
  };
  for (const auto& [label, text] : variants) {
    INFO(label);
    std::istringstream in(text);
    const Trace t = read_trace_csv(in, {});
    REQUIRE(t.size() == 2);
    CHECK(t.time() == std::vector<double>{0.0, 0.5});
    REQUIRE(t.has("beta"));
    REQUIRE(t.has("p"));
    CHECK(t.channel("beta").unit == "deg");
    CHECK(t.channel("p").unit == "deg/s");
    CHECK(t.values("beta") == std::vector<double>{1.25, -2.0});
    CHECK(t.values("p") == std::vector<double>{3.0, 4.5});
    CHECK(t.channels().size() == 2);
  }
}

TEST_CASE("csv: delimiter - unit row and comments are reported", "[io][csv]") {
  const auto t = parse("# a\n#b\ntime;beta\ns;rad\n0;1\n");
  CHECK(t.delimiter == ';');
  CHECK(t.unit_row);
  CHECK(t.header_line == 3);
  CHECK(t.first_data_line == 5);
  CHECK(t.comments == std::vector<std::string>{"a", "b"});
  CHECK(t.columns[1].unit == "rad");
  // A unit row makes the whole header text the name: "beta_deg" + unit row "rad".
  const auto u = parse("time_s,beta_deg\ns,rad\n0,1\n");
  CHECK(u.columns[1].name == "beta_deg");
  CHECK(u.columns[1].unit == "rad");
  // Quoted delimiter inside a name, escaped quote.
  const auto q = parse("time_s,\"a,b \"\"x\"\" [deg]\"\n0,1\n");
  CHECK(q.columns[1].name == "a,b \"x\"");
  CHECK(q.columns[1].unit == "deg");
}

TEST_CASE("csv: suffix tokens - longest first - unknown suffix means no unit", "[io][csv]") {
  const auto t = parse(
      "time_s,p_deg_s,ay_ft_s2,az_m_s2,n_g,delta_r_sas_deg,p_ocr_damaged,x_rad_s,flap_pct\n"
      "0,1,2,3,4,5,0,6,7\n");
  const std::vector<std::tuple<std::string, std::string, bool>> want{
      {"time", "s", true},          {"p", "deg/s", true}, {"ay", "ft/s^2", true},
      {"az", "m/s^2", true},        {"n", "g", true},     {"delta_r_sas", "deg", true},
      {"p_ocr_damaged", "", false}, {"x", "rad/s", true}, {"flap", "%", true}};
  REQUIRE(t.columns.size() == want.size());
  for (std::size_t k = 0; k < want.size(); ++k) {
    INFO(k);
    CHECK(t.columns[k].name == std::get<0>(want[k]));
    CHECK(t.columns[k].unit == std::get<1>(want[k]));
    CHECK(t.columns[k].unit_given == std::get<2>(want[k]));
  }
}

TEST_CASE("csv: missing values kept as NaN and counted", "[io][csv]") {
  const auto t = parse("time_s,a_deg,b_deg\n0,,1\n1,NaN,NA\n2,3,N/A\n3,nan,4\n");
  const auto& a = t.columns[1];
  const auto& b = t.columns[2];
  CHECK(a.missing_count == 3);
  CHECK(a.first_missing_line == 2);
  CHECK(b.missing_count == 2);
  CHECK(b.first_missing_line == 3);
  CHECK(std::isnan(a.values[0]));
  CHECK(a.values[2] == 3.0);
  CHECK(b.values[0] == 1.0);
  CHECK(std::isnan(b.values[2]));
}

TEST_CASE("csv: numbers are parsed exactly (shortest round trip)", "[io][csv]") {
  // Decimal strings whose nearest doubles are known independently of the parser.
  const auto t = parse(
      "time_s,x\n0,0.1\n1,1e-300\n2,-4.9406564584124654e-324\n3,1.7976931348623157e308\n"
      "4,0.30000000000000004\n");
  const auto& x = t.columns[1].values;
  CHECK(x[0] == 0.1);
  CHECK(x[1] == 1e-300);
  CHECK(x[2] == -std::numeric_limits<double>::denorm_min());
  CHECK(x[3] == std::numeric_limits<double>::max());
  CHECK(x[4] == 0.1 + 0.2);
  CHECK(x[4] != 0.3);
}

TEST_CASE("csv: write then read a Trace exactly", "[io][csv]") {
  std::vector<double> time;
  std::vector<double> beta, p, ay, odd, dimless, flags;
  for (int i = 0; i < 500; ++i) {
    time.push_back(i * 0.01 + 1e-9 * std::sin(i));  // jittered, not representable in decimal
    beta.push_back(std::sin(0.37 * i) / 3.0);
    p.push_back(std::exp(-0.01 * i) * 1e5 / 7.0);
    ay.push_back(i == 7 ? std::numeric_limits<double>::quiet_NaN() : -1.0 / (i + 1));
    odd.push_back(std::nextafter(1.0, 2.0) * i);
    dimless.push_back(i % 3);
    flags.push_back(std::ldexp(1.0, -1070 + i % 40));  // subnormals
  }
  const Trace original(time,
                       {{"beta", "deg", beta},
                        {"p", "deg/s", p},
                        {"ay", "ft/s^2", ay},
                        {"length_s", "ft", odd},
                        {"count_s", "", dimless},
                        {"tiny", "1", flags}},
                       {{"case", "mc135 cruise1"}, {"note", "two\nlines \\ backslash"}});
  std::stringstream io;
  write_trace_csv(original, io);
  const std::string text = io.str();
  CHECK(text.rfind("# fqcheck trace v1\n", 0) == 0);
  CHECK(text.find("time_s,beta_deg,p_deg_s,ay_ft_s2,length_s [ft],count_s [],tiny [1]\n") !=
        std::string::npos);
  std::istringstream in(text);
  const Trace back = read_trace_csv(in, {});
  REQUIRE(back.size() == original.size());
  CHECK(back.time() == original.time());
  REQUIRE(back.channels().size() == original.channels().size());
  for (std::size_t k = 0; k < original.channels().size(); ++k) {
    const auto& a = original.channels()[k];
    const auto& b = back.channels()[k];
    INFO(a.name);
    CHECK(a.name == b.name);
    CHECK(a.unit == b.unit);
    for (std::size_t i = 0; i < a.values.size(); ++i) {
      if (std::isnan(a.values[i])) {
        CHECK(std::isnan(b.values[i]));
      } else if (a.values[i] != b.values[i]) {
        FAIL_CHECK("sample " << i << ": " << a.values[i] << " != " << b.values[i]);
      }
    }
  }
  CHECK(back.metadata().at("case") == "mc135 cruise1");
  CHECK(back.metadata().at("note") == "two\nlines \\ backslash");
}

TEST_CASE("csv: writer refuses infinite values", "[io][csv]") {
  const Trace t({0.0, 1.0}, {{"beta", "deg", {0.0, std::numeric_limits<double>::infinity()}}});
  std::ostringstream out;
  CHECK_THROWS_AS(write_trace_csv(t, out), std::invalid_argument);
}

TEST_CASE("csv: malformed corpus gives InputError with line and column", "[io][csv]") {
  struct Bad {
    std::string file;
    long line;
    long column;
    std::string key;
    std::string message;
  };
  const std::vector<Bad> corpus{
      {"truncated_row.csv", 3, 8, "p_deg_s", "truncated row"},
      {"text_in_numeric.csv", 3, 9, "p_deg_s", "'abc' is not a number"},
      {"duplicate_time.csv", 4, 1, "time_s", "duplicate time"},
      {"decreasing_time.csv", 4, 1, "time_s", "time decreases"},
      {"missing_time_channel.csv", 1, 1, "time", "no time column"},
      {"unknown_unit_bracket.csv", 1, 12, "beta [furlong]", "unknown unit 'furlong'"},
      {"unknown_unit_row.csv", 2, 7, "p", "unknown unit 'degrees/s'"},
      {"empty.csv", 1, 1, "", "empty file"},
      {"only_comments.csv", 2, 1, "", "no header row"},
      {"header_only.csv", 1, 1, "", "no data rows"},
      {"extra_field.csv", 3, 13, "", "4 fields, the header has 3"},
      {"duplicate_column.csv", 1, 17, "beta_rad", "duplicate column name 'beta'"},
      {"unterminated_quote.csv", 1, 8, "", "unterminated quoted field"},
      {"infinite_value.csv", 2, 5, "beta_deg", "infinite"},
      {"binary_garbage.csv", 3, 5, "", "NUL byte"},
      {"binary_header.csv", 1, 5, "", "control character 0x02"},
      {"decimal_comma_without_option.csv", 3, 1, "time", "give csv.decimal = \",\""},
      {"irig_hour_out_of_range.csv", 4, 1, "time", "hour 24 is not 0-23"},
      {"time_is_text.csv", 2, 1, "time_s", "'start' is not a number; time must be numbers"},
      {"iso_zone_on_some_stamps.csv", 3, 1, "time", "has no time zone"},
  };
  for (const auto& b : corpus) {
    INFO(b.file);
    const auto path = std::string(FQCHECK_TEST_DATA_DIR) + "/bad/" + b.file;
    try {
      (void)read_trace_csv_file(path);
      FAIL_CHECK("accepted");
    } catch (const InputError& e) {
      INFO(e.what());
      CHECK(e.where().file == path);
      CHECK(e.where().line == b.line);
      CHECK(e.where().column == b.column);
      CHECK(e.where().key == b.key);
      CHECK_THAT(e.message(), Catch::Contains(b.message));
      CHECK_THAT(std::string(e.what()), Catch::StartsWith(path + ":" + std::to_string(b.line) +
                                                          ":" + std::to_string(b.column)));
    }
  }
}

TEST_CASE("csv: a 2 GB line stops at the cap - quickly", "[io][csv]") {
  EndlessLine source(std::size_t{2} << 30);
  std::istream in(&source);
  CsvReadOptions o;
  o.source_name = "endless.csv";
  try {
    (void)read_csv(in, o);
    FAIL("accepted a 2 GB line");
  } catch (const InputError& e) {
    CHECK(e.where().line == 1);
    CHECK(e.where().column == (1L << 20) + 1);
    CHECK_THAT(e.message(), Catch::Contains("longer than 1048576 bytes"));
  }
  // Stops after the cap: it reads at most a few MiB of the 2 GB (a count, not a timing).
  CHECK(source.produced <= (std::size_t{4} << 20));
  // Also after a valid header, on a later line.
  const std::string text = "time_s,x\n0,1\n" + std::string(300, '1') + "\n";
  o.max_line_bytes = 256;
  const auto e = parse_error(text, o);
  CHECK(e.where().line == 3);
  CHECK(e.where().column == 257);
}

TEST_CASE("csv: 100k-column headers are checked for duplicates in linear time", "[io][csv]") {
  // A quadratic duplicate check took 51 s at 40k columns and over a minute at 100k (no
  // wall-clock bound here: timings belong to bench/; the CTest timeout catches a relapse).
  constexpr std::size_t kColumns = 100000;
  std::string header = "time_s";
  for (std::size_t k = 1; k < kColumns; ++k) header += ",c" + std::to_string(k);
  std::string row = "0";
  for (std::size_t k = 1; k < kColumns; ++k) row += ",0";
  SECTION("without duplicates: accepted, as a table and as a trace") {
    const auto t = parse(header + "\n" + row + "\n1" + row.substr(1) + "\n");
    CHECK(t.columns.size() == kColumns);
    CHECK(t.columns.back().name == "c99999");
    std::istringstream in(header + "\n" + row + "\n");
    const auto trace = read_trace_csv(in);
    CHECK(trace.channels().size() == kColumns - 1);
  }
  SECTION("without duplicates, with a unit row: accepted") {
    std::string units = "s";
    for (std::size_t k = 1; k < kColumns; ++k) units += ",deg";
    const auto t = parse(header + "\n" + units + "\n" + row + "\n");
    CHECK(t.unit_row);
    CHECK(t.columns.size() == kColumns);
    CHECK(t.columns[kColumns / 2].unit == "deg");
  }
  SECTION("one duplicate at the end: refused with its name and place") {
    const std::string dup = header + ",c50000";
    const auto e = parse_error(dup + "\n" + row + ",0\n");
    CHECK(e.where().line == 1);
    CHECK(e.where().column == static_cast<long>(header.size()) + 2);
    CHECK(e.where().key == "c50000");
    CHECK(e.message() == "duplicate column name 'c50000' (also 'c50000')");
  }
  SECTION("a duplicate made by the unit row: refused with its name") {
    // "y_deg" is (y, deg) from its suffix; with a unit row it is named "y_deg", as the
    // bracketed column after it.
    const std::string dup = header + ",y_deg,y_deg [deg]";
    std::string units = "s";
    for (std::size_t k = 1; k < kColumns + 2; ++k) units += ",deg";
    const auto e = parse_error(dup + "\n" + units + "\n" + row + ",0,0\n");
    CHECK(e.where().line == 1);
    CHECK(e.where().column == static_cast<long>(header.size()) + 8);
    CHECK(e.where().key == "y_deg [deg]");
    CHECK(e.message() == "duplicate column name 'y_deg'");
  }
}

TEST_CASE("csv: odd but valid input", "[io][csv]") {
  // Single column, no delimiter; file without final newline; CR only at line end.
  const auto t = parse("time_s\n0\n1");
  CHECK(t.rows() == 2);
  CHECK(t.delimiter == ',');
  // Empty-only rows are missing values, not a unit row.
  const auto u = parse("time_s,a_deg\n0,\n1,2\n");
  CHECK_FALSE(u.unit_row);
  CHECK(u.columns[1].missing_count == 1);
  // A second row of text that is not units is an error at that field.
  const auto e = parse_error("time,beta\ns,hello\n0,1\n");
  CHECK(e.where().line == 2);
  CHECK(e.where().column == 3);
  CHECK(e.where().key == "beta");
  // A missing time value is an error, not a NaN time.
  const auto m = parse_error("time_s,a\n0,1\n,2\n");
  CHECK(m.where().line == 3);
  CHECK(m.where().column == 1);
  CHECK_THAT(m.message(), Catch::Contains("missing time"));
  // Long but legal lines (the line buffer grows from 64 KiB to the cap).
  const auto big = parse("# " + std::string(700000, 'x') + "\ntime_s,a\n0,1\n1," +
                         std::string(300000, '0') + "2\n");
  CHECK(big.rows() == 2);
  CHECK(big.columns[1].values[1] == 2.0);
  CHECK(big.comments.front().size() == 700000);
  // Several escaped quoted fields on one line (regression: views into reallocated scratch
  // storage, found by fuzz_csv under ASan).
  const auto esc =
      parse("time_s,\"a\"\"1\",\"b\"\"2\",\"c\"\"3\",\"d\"\"4\",\"e\"\"5\"\n0,1,2,3,4,5\n");
  REQUIRE(esc.columns.size() == 6);
  CHECK(esc.columns[1].name == "a\"1");
  CHECK(esc.columns[5].name == "e\"5");
  // Two time columns are ambiguous.
  const auto two = parse_error("time_s,t_ms\n0,1\n");
  CHECK(two.where().column == 8);
  CHECK_THAT(two.message(), Catch::Contains("second time column"));
  // A CR inside a line is rejected.
  const auto cr = parse_error("time_s,a\n0,1\r2\n");
  CHECK(cr.where().line == 2);
  CHECK(cr.where().column == 4);
}

TEST_CASE("csv: the published Appendix D traces read as they are", "[io][csv]") {
  const auto path =
      std::string(FQCHECK_TEST_DATA_DIR) + "/published/mc135_cruise1_aileron_step_1deg.csv";
  const Trace t = read_trace_csv_file(path);
  CHECK(t.size() == 91);  // mc135-airframe.md section 6.6: t = 0.0-9.0 s, 91 rows
  CHECK(t.time().front() == 0.0);
  CHECK(t.time().back() == 9.0);
  CHECK(t.channel("p").unit == "deg/s");
  CHECK(t.channel("beta").unit == "deg");
  CHECK(t.channel("p_ocr_damaged").unit == "");
  CHECK(std::isnan(t.values("p")[0]));  // "left empty" in the transcription
  CHECK(t.values("p")[1] == 0.07106);
}

TEST_CASE("csv: the time column is found in any case", "[io][csv]") {
  for (const std::string header : {"time", "Time", "TIME", "t", "T", "Time [s]", "TIME_s"}) {
    INFO(header);
    std::istringstream in(header + ",beta_deg\n0,1\n0.5,2\n");
    const Trace t = read_trace_csv(in);
    CHECK(t.time() == std::vector<double>{0.0, 0.5});
    CHECK(t.channels().size() == 1);
  }
}

TEST_CASE("csv: IRIG and ISO 8601 time stamps are seconds from the first sample", "[io][csv]") {
  // Expected seconds by hand from the calendar (day of year, month lengths, leap years).
  struct Row {
    std::string label;
    std::vector<std::string> stamps;
    std::vector<double> seconds;
    CsvTimeFormat format;
  };
  const std::vector<Row> rows{
      {"irig in one second",
       {"212:13:31:52.350", "212:13:31:52.360", "212:13:31:52.400"},
       {0.0, 0.01, 0.05},
       CsvTimeFormat::irig},
      {"irig across midnight",
       {"212:23:59:59.995", "213:00:00:00.005"},
       {0.0, 0.01},
       CsvTimeFormat::irig},
      {"irig across the hour",
       {"212:13:59:59.5", "212:14:00:00.5"},
       {0.0, 1.0},
       CsvTimeFormat::irig},
      {"irig whole seconds - the whole year",
       {"001:00:00:00", "001:00:00:01", "366:23:59:59"},
       {0.0, 1.0, 365.0 * 86400.0 + 86399.0},
       CsvTimeFormat::irig},
      {"irig short day - many fraction digits",
       {"5:00:00:00.1234567890123456789", "5:00:00:01.25"},
       {0.0, 1.25 - 0.123456789012345},
       CsvTimeFormat::irig},
      {"iso Z",
       {"2026-12-15T10:31:52.350Z", "2026-12-15T10:31:52.360Z"},
       {0.0, 0.01},
       CsvTimeFormat::iso8601},
      {"iso across New Year",
       {"2026-12-31T23:59:59.5Z", "2027-01-01T00:00:00.5Z"},
       {0.0, 1.0},
       CsvTimeFormat::iso8601},
      {"iso leap day",
       {"2024-02-28T12:00:00Z", "2024-02-29T12:00:00Z", "2024-03-01T12:00:00Z"},
       {0.0, 86400.0, 172800.0},
       CsvTimeFormat::iso8601},
      {"iso zones (09:00Z - 09:30Z - 10:00Z)",
       {"2026-12-15T10:00:00+01:00", "2026-12-15T09:30:00Z", "2026-12-15T05:00:00-0500"},
       {0.0, 1800.0, 3600.0},
       CsvTimeFormat::iso8601},
      {"iso without zone - blank separator",
       {"2026-12-15 10:31:52", "2026-12-15 10:31:53.25"},
       {0.0, 1.25},
       CsvTimeFormat::iso8601},
      {"numbers are not shifted", {"0.5", "1"}, {0.5, 1.0}, CsvTimeFormat::number},
  };
  for (const auto& row : rows) {
    INFO(row.label);
    std::string text = "time,beta_deg\n";
    for (const auto& s : row.stamps) text += s + ",1\n";
    const auto table = parse(text);
    CHECK(table.time_format == row.format);
    if (row.format != CsvTimeFormat::number) {
      CHECK(table.time_origin == row.stamps.front());
      CHECK(table.time_origin_line == 2);
    }
    std::istringstream in(text);
    const Trace t = read_trace_csv(in);
    REQUIRE(t.size() == row.seconds.size());
    for (std::size_t i = 0; i < t.size(); ++i) {
      CHECK(t.time()[i] == Approx(row.seconds[i]).margin(1e-12));
    }
    if (row.format == CsvTimeFormat::number) {
      CHECK_FALSE(t.metadata().count("note.time_base"));
    } else {
      CHECK_THAT(t.metadata().at("note.time_base"), Catch::Contains(row.stamps.front()));
    }
  }
  // A comma before the fraction (ISO 8601 allows it) in a ';' file.
  const auto comma = parse("time;x\n212:13:31:52,25;1\n212:13:31:53,5;2\n");
  CHECK(comma.columns[0].values[1] == Approx(1.25).margin(1e-12));
}

TEST_CASE("csv: bad time stamps are errors at the field", "[io][csv]") {
  struct Bad {
    std::string label;
    std::string rows;  // after the header "time,x"
    long line;
    std::string message;
    CsvTimeFormat format = CsvTimeFormat::automatic;
  };
  const std::vector<Bad> bad{
      {"day 0", "000:00:00:00.0,1\n", 2, "day of year 0 is not 1-366"},
      {"day 367", "367:00:00:00,1\n", 2, "day of year 367 is not 1-366"},
      {"minute 60", "212:13:60:00,1\n", 2, "minute 60 is not 0-59"},
      {"second 60", "212:13:31:60,1\n", 2, "second 60 is not 0-59"},
      {"no digit after the point", "212:13:31:52.,1\n", 2, "no digit after the decimal"},
      {"trailing text", "212:13:31:52.350 UTC,1\n", 2, "unexpected ' UTC'"},
      {"New Year", "366:23:59:59.9,1\n001:00:00:00.0,2\n", 3, "IRIG time has no year"},
      {"duplicate stamp", "212:13:31:52.350,1\n212:13:31:52.350,2\n", 3, "duplicate time"},
      {"a number among stamps", "212:13:31:52.350,1\n5,2\n", 3, "'5' is not an IRIG time stamp"},
      {"a stamp among numbers", "0,1\n212:13:31:52.350,2\n", 3,
       "'212:13:31:52.350' is not a number (an IRIG time stamp)"},
      {"iso 30 February", "2026-02-30T00:00:00Z,1\n", 2, "day 30 is not 1-28 (2026-02)"},
      {"iso month 13", "2026-13-01T00:00:00Z,1\n", 2, "month 13 is not 1-12"},
      {"iso bad zone", "2026-12-15T10:00:00+1,1\n", 2, "expected a zone"},
      {"iso zone too far", "2026-12-15T10:00:00+24:00,1\n", 2, "out of range"},
      {"iso without time", "2026-12-15,1\n", 2, "expected 'T' and hh:mm:ss"},
      {"iso hour 24", "2026-12-15T24:00:00Z,1\n", 2, "hour 24 is not 0-23"},
      {"irig format given - a number", "0.5,1\n", 2, "'0.5' is not an IRIG time stamp",
       CsvTimeFormat::irig},
      {"number format given - a stamp", "212:13:31:52.350,1\n", 2,
       "is not a number (an IRIG time stamp)", CsvTimeFormat::number},
      {"iso format given - an irig stamp", "212:13:31:52.350,1\n", 2,
       "is not an ISO 8601 time stamp", CsvTimeFormat::iso8601},
  };
  for (const auto& b : bad) {
    INFO(b.label);
    CsvReadOptions o;
    o.time_format = b.format;
    const auto e = parse_error("time,x\n" + b.rows, o);
    CHECK(e.where().line == b.line);
    CHECK(e.where().column == 1);
    CHECK(e.where().key == "time");
    CHECK_THAT(e.message(), Catch::Contains(b.message));
  }
}

TEST_CASE("csv: decimal comma", "[io][csv]") {
  CsvReadOptions o;
  o.decimal_separator = ',';
  for (const std::string text :
       {"time;beta_deg\n0;1,25\n0,5;-2,5e-1\n", "time\tbeta_deg\n0\t1,25\n0,5\t-2,5e-1\n"}) {
    std::istringstream in(text);
    const Trace t = read_trace_csv(in, o);
    CHECK(t.time() == std::vector<double>{0.0, 0.5});
    CHECK(t.values("beta") == std::vector<double>{1.25, -0.25});
  }
  struct Bad {
    std::string label;
    std::string text;
    long line, column;
    std::string message;
  };
  const std::vector<Bad> bad{
      {"',' delimiter", "time,beta_deg\n0,1\n", 1, 1, "is ambiguous"},
      {"a point in a number", "time;beta_deg\n0;1.234\n", 2, 3,
       "a thousands separator or a decimal point? Ambiguous"},
      {"a point in the time", "time;beta_deg\n0.5;1\n", 2, 1, "Ambiguous"},
  };
  for (const auto& b : bad) {
    INFO(b.label);
    const auto e = parse_error(b.text, o);
    CHECK(e.where().line == b.line);
    CHECK(e.where().column == b.column);
    CHECK_THAT(e.message(), Catch::Contains(b.message));
  }
  // Text with points is text, not an ambiguous number.
  std::istringstream in("time;date;beta_deg\n0;15.12.2026;1,5\n1;15.12.2026;2\n");
  const Trace t = read_trace_csv(in, o);
  CHECK(t.values("beta") == std::vector<double>{1.5, 2.0});
  CHECK_THAT(t.metadata().at("note.text_columns"), Catch::Contains("'date'"));
  // Without the option a decimal-comma column is refused with the hint, not skipped as text.
  const auto e = parse_error("time;beta_deg\n0;1,5\n1;2,5\n");
  CHECK(e.where().line == 2);
  CHECK(e.where().column == 3);
  CHECK(e.where().key == "beta_deg");
  CHECK_THAT(e.message(), Catch::Contains("give csv.decimal = \",\""));
  CHECK_THROWS_AS(
      [] {
        CsvReadOptions bad_option;
        bad_option.decimal_separator = ';';
        std::istringstream s("time\n0\n");
        return read_csv(s, bad_option);
      }(),
      std::invalid_argument);
}

TEST_CASE("csv: text columns are read as text - skipped with a note", "[io][csv]") {
  const std::string text =
      "time_s,IRIG,EVENT,beta_deg\n"
      "0,212:13:31:52.350,,1\n"
      "0.1,212:13:31:52.450,EVT1,2\n"
      "0.2,212:13:31:52.550,,3\n";
  const auto table = parse(text);
  const auto& irig = table.columns[1];
  const auto& event = table.columns[2];
  CHECK(irig.text);
  CHECK(irig.text_count == 3);
  CHECK(irig.first_text_line == 2);
  CHECK(irig.first_text_column == 3);
  CHECK(irig.first_text == "212:13:31:52.350");
  CHECK(event.text);  // the first non-missing field decides
  CHECK(event.text_count == 1);
  CHECK(event.first_text_line == 3);
  CHECK(event.first_text_column == 22);
  CHECK_FALSE(table.columns[3].holds_text());
  std::istringstream in(text);
  const Trace t = read_trace_csv(in);
  CHECK(t.channels().size() == 1);
  CHECK(t.values("beta") == std::vector<double>{1.0, 2.0, 3.0});
  const auto& note = t.metadata().at("note.text_columns");
  CHECK_THAT(note, Catch::Contains("'IRIG' ('212:13:31:52.350' at line 2, 3 text fields)"));
  CHECK_THAT(note, Catch::Contains("'EVENT' ('EVT1' at line 3, 1 text field)"));
  // Numbers with a text field further down: refused where the text is.
  const auto mixed = parse_error("time_s,flag,beta_deg\n0,0,1\n0.1,EVT1,2\n");
  CHECK(mixed.where().line == 3);
  CHECK(mixed.where().column == 5);
  CHECK(mixed.where().key == "flag");
  CHECK(mixed.message() == "'EVT1' is not a number");
  // Control characters are binary data in a text column too.
  const auto binary = parse_error("time_s,EVENT\n0,EVT1\n1,EV\x01T\n");
  CHECK(binary.where().line == 3);
  CHECK(binary.where().column == 5);
  CHECK_THAT(binary.message(), Catch::Contains("control character 0x01"));
  // A unit row is still recognised beside a time column of stamps.
  const auto units = parse("time,beta\n,deg\n212:13:31:52.350,1\n212:13:31:52.360,2\n");
  CHECK(units.unit_row);
  CHECK(units.time_format == CsvTimeFormat::irig);
}
