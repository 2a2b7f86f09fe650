#include <catch2/catch.hpp>
#include <chrono>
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
  const auto start = std::chrono::steady_clock::now();
  try {
    (void)read_csv(in, o);
    FAIL("accepted a 2 GB line");
  } catch (const InputError& e) {
    CHECK(e.where().line == 1);
    CHECK(e.where().column == (1L << 20) + 1);
    CHECK_THAT(e.message(), Catch::Contains("longer than 1048576 bytes"));
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  CHECK(source.produced <= (std::size_t{4} << 20));  // read at most a few MiB of it
  CHECK(seconds < 1.0);
  // Also after a valid header, on a later line.
  const std::string text = "time_s,x\n0,1\n" + std::string(300, '1') + "\n";
  o.max_line_bytes = 256;
  const auto e = parse_error(text, o);
  CHECK(e.where().line == 3);
  CHECK(e.where().column == 257);
}

TEST_CASE("csv: 100k-column headers are checked for duplicates in linear time", "[io][csv]") {
  // A quadratic duplicate check took 51 s at 40k columns and over a minute at 100k.
  constexpr std::size_t kColumns = 100000;
  std::string header = "time_s";
  for (std::size_t k = 1; k < kColumns; ++k) header += ",c" + std::to_string(k);
  std::string row = "0";
  for (std::size_t k = 1; k < kColumns; ++k) row += ",0";
  const auto start = std::chrono::steady_clock::now();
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
  // Generous bound (no timing tests otherwise): quadratic code takes minutes here.
  CHECK(std::chrono::steady_clock::now() - start < std::chrono::seconds(5));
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
