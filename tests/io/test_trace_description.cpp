#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <sstream>

#include "fqcheck/core/error.hpp"
#include "fqcheck/core/units.hpp"
#include "fqcheck/io/trace_description.hpp"

using namespace fqcheck;
using namespace fqcheck::io;

namespace {
const std::string kData = FQCHECK_TEST_DATA_DIR;

CsvTable table_from(const std::string& text, std::vector<std::string> time_names = {"time", "t"}) {
  std::istringstream in(text);
  CsvReadOptions o;
  o.source_name = "data.csv";
  o.time_column_names = std::move(time_names);
  return read_csv(in, o);
}
}  // namespace

TEST_CASE("trace description: the documented example maps - converts and flips", "[io][desc]") {
  const auto d = read_trace_description_file(kData + "/traces/recorder_example.toml");
  REQUIRE(d.data_file);
  CHECK(d.aileron_convention == SignConvention::standard);
  REQUIRE(d.segments.size() == 1);
  CHECK(d.segments[0].kind == ManeuverKind::rudder_doublet);
  CHECK(d.segments[0].magnitude_deg == 5.0);
  CHECK(d.segments[0].where.line == 39);  // the [[segments]] header
  const Trace t = read_described_trace(d);
  REQUIRE(t.size() == 3);
  CHECK(t.time() == std::vector<double>{0.0, 0.1, 0.2});
  // Units canonical, names canonical, unmapped CABIN_T dropped.
  CHECK(t.channels().size() == 8);
  for (const auto& [name, unit] : canonical_channel_units()) {
    if (t.has(name)) CHECK(t.channel(name).unit == unit);
  }
  CHECK_FALSE(t.has("CABIN_T"));
  const double r2d = 180.0 / 3.14159265358979323846;
  // Row 2 (t = 0.1 s): expected values computed by hand from the CSV and the description.
  CHECK(t.values("beta")[1] == Approx(-0.002 * r2d).epsilon(1e-14));  // sign -1, rad -> deg
  CHECK(t.values("p")[1] == Approx(0.01 * r2d).epsilon(1e-14));
  CHECK(t.values("r")[1] == 0.1);
  CHECK(t.values("phi")[2] == Approx(0.1).epsilon(1e-12));  // 0.6 - 0.5 offset
  CHECK(t.values("ay")[1] == Approx(0.01 * standard_gravity_ft_s2).epsilon(1e-14));
  CHECK(t.values("delta_a")[1] == 1.0);  // -(0.5 x -2.0): standard aileron flipped
  CHECK(t.values("delta_a")[2] == 2.0);
  CHECK(t.values("delta_r")[1] == 1.0);  // rudder never flipped
  CHECK(t.values("delta_r_sas")[2] == 0.5);
  CHECK(std::isnan(t.values("beta")[2]));
  CHECK(t.metadata().at("missing.beta") == "1 values, first at line 6");
  CHECK(t.metadata().at("condition") == "cruise1");
  CHECK_THAT(t.metadata().at("map.delta_a"), Catch::Contains("flipped"));
}

TEST_CASE("trace description: sign conventions per control", "[io][desc]") {
  const std::string csv = "t_s,A_deg,R_deg\n0,1,1\n1,2,2\n";
  struct Row {
    std::string toml;
    double aileron;
    double rudder;
  };
  const std::vector<Row> rows{
      {"[channels.delta_a]\ncolumn='A'\n[channels.delta_r]\ncolumn='R'\n", 2.0, 2.0},
      {"[conventions]\naileron='standard'\n[channels.delta_a]\ncolumn='A'\n"
       "[channels.delta_r]\ncolumn='R'\n",
       -2.0, 2.0},
      {"[conventions]\nrudder='standard'\n[channels.delta_a]\ncolumn='A'\n"
       "[channels.delta_r]\ncolumn='R'\n",
       2.0, 2.0},
      {"[channels.delta_a]\ncolumn='A'\nconvention='standard'\n[channels.delta_r]\ncolumn='R'\n"
       "sign=-1\n",
       -2.0, -2.0},
      {"[conventions]\naileron='standard'\n[channels.delta_a]\ncolumn='A'\nconvention='thesis'\n"
       "[channels.delta_r]\ncolumn='R'\n",
       2.0, 2.0},
  };
  for (const auto& row : rows) {
    INFO(row.toml);
    auto d = parse_trace_description("[time]\ncolumn='t'\n" + row.toml, "d.toml");
    const auto t = apply_trace_description(table_from(csv), d);
    CHECK(t.values("delta_a")[1] == row.aileron);
    CHECK(t.values("delta_r")[1] == row.rudder);
  }
}

TEST_CASE("trace description: default description and --map overrides", "[io][desc]") {
  const std::string csv = "time_s,beta_deg,P,yaw,extra_g\n0,1,0.5,3,0.1\n1,2,1.0,4,0.2\n";
  auto d = default_trace_description();
  {
    const auto t = apply_trace_description(table_from(csv), d);
    CHECK(t.has("beta"));
    CHECK(t.has("P"));  // unmapped, kept (no unit: dimensionless)
    CHECK(t.has("extra"));
    CHECK_FALSE(t.has("p"));
  }
  apply_channel_map_overrides(
      d, {parse_channel_map_override("p=P:rad/s"), parse_channel_map_override("r=yaw:deg_s")});
  const auto t = apply_trace_description(table_from(csv), d);
  CHECK(t.values("p")[1] == Approx(180.0 / 3.14159265358979323846).epsilon(1e-14));
  CHECK(t.values("r")[0] == 3.0);
  CHECK(t.channel("r").unit == "deg/s");
  CHECK_FALSE(t.has("P"));
  // An override is required: a wrong column is an error at the CSV header.
  apply_channel_map_overrides(d, {parse_channel_map_override("ay=NOPE")});
  try {
    (void)apply_trace_description(table_from(csv), d);
    FAIL("accepted");
  } catch (const InputError& e) {
    CHECK(e.where().file == "data.csv");
    CHECK(e.where().line == 1);
    CHECK(e.where().key == "--map ay");
    CHECK_THAT(e.message(), Catch::Contains("'NOPE' not found"));
  }
}

TEST_CASE("trace description: --map text parsing", "[io][desc]") {
  const auto a = parse_channel_map_override("beta=BETA VANE:rad");
  CHECK(a.channel == "beta");
  CHECK(a.column == "BETA VANE");
  CHECK(a.unit == std::optional<std::string>("rad"));
  const auto b = parse_channel_map_override("time=T");
  CHECK(b.column == "T");
  CHECK_FALSE(b.unit);
  struct Bad {
    std::string text;
    long column;
    std::string message;
  };
  const std::vector<Bad> bad{
      {"beta", 1, "expected NAME=COLUMN"},
      {"sideslip=B", 1, "unknown channel 'sideslip'"},
      {"beta=B:furlong", 8, "unknown unit 'furlong'"},
      {"p=P:deg", 5, "angle unit; p needs angular rate"},
      {"time=T:deg", 8, "time needs time"},
      {"beta=", 6, "empty column name"},
      {"beta=:deg", 6, "empty column name"},
  };
  for (const auto& x : bad) {
    INFO(x.text);
    try {
      (void)parse_channel_map_override(x.text);
      FAIL_CHECK("accepted");
    } catch (const InputError& e) {
      CHECK(e.where().key == "--map");
      CHECK(e.where().column == x.column);
      CHECK_THAT(e.message(), Catch::Contains(x.message));
    }
  }
}

TEST_CASE("trace description: bad files name file - line - column and key", "[io][desc]") {
  struct Bad {
    std::string file;
    long line;
    long column;
    std::string key;
    std::string message;
  };
  const std::vector<Bad> corpus{
      {"description_syntax.toml", 2, 0, "", ""},  // toml++ position; line checked, message any
      {"description_unknown_key.toml", 3, 1, "channels.beta.colour",
       "unknown key 'colour' (known keys: column, unit, scale, offset, sign, convention, "
       "optional)"},
      {"description_unknown_channel.toml", 1, 11, "channels.sideslip",
       "unknown key 'sideslip' (known keys: beta, p, r, phi, psi, ay, delta_a, delta_r, "
       "delta_r_pilot, delta_r_sas)"},
      {"description_wrong_dimension.toml", 6, 8, "channels.p.unit", "needs angular rate"},
      {"description_missing_channel.toml", 8, 1, "channels.r", "column 'YAW_RATE_2' not found"},
      {"description_bad_segment.toml", 2, 8, "segments[0].kind", "unknown maneuver kind"},
      {"description_unit_conflict.toml", 5, 1, "channels.beta", "contradicts the CSV header"},
      {"description_bad_time_format.toml", 3, 10, "time.format",
       "unknown time format 'julian' (auto, number, irig, iso8601)"},
      {"description_stamps_with_unit.toml", 4, 8, "time.unit",
       "applies to numbers only: time.format = \"irig\" reads time stamps"},
      {"description_bad_decimal.toml", 3, 11, "csv.decimal", "';' is not a decimal separator"},
      {"description_segment_missing_start.toml", 1, 1, "segments.roll1.start_s",
       "missing required key 'start_s'"},
      {"description_channel_wrong_type.toml", 2, 10, "channels.p.column",
       "expected a string, got an integer"},
  };
  for (const auto& b : corpus) {
    INFO(b.file);
    const auto path = kData + "/bad/" + b.file;
    try {
      const auto d = read_trace_description_file(path);
      (void)read_described_trace(d);
      FAIL_CHECK("accepted");
    } catch (const InputError& e) {
      INFO(e.what());
      CHECK(e.where().file == path);
      CHECK(e.where().line == b.line);
      if (b.column > 0) CHECK(e.where().column == b.column);
      CHECK(e.where().column > 0);
      CHECK(e.where().key == b.key);
      CHECK_THAT(e.message(), Catch::Contains(b.message));
    }
  }
}

TEST_CASE("trace description: data errors are located in the CSV", "[io][desc]") {
  // Time checked while streaming under the description's column name.
  const auto d = parse_trace_description("[time]\ncolumn = 'T'\n", "d.toml");
  const std::string path = "/tmp/fqcheck_flighttest_desc_dup.csv";
  {
    std::ofstream out(path);
    out << "T [s],x\n0,1\n1,2\n1,3\n";
  }
  try {
    (void)read_described_trace(d, path);
    FAIL("accepted");
  } catch (const InputError& e) {
    CHECK(e.where().file == path);
    CHECK(e.where().line == 4);
    CHECK(e.where().column == 1);
    CHECK_THAT(e.message(), Catch::Contains("duplicate time"));
  }
  // A canonical channel without any unit is an error (never a guess).
  auto dd = parse_trace_description("[channels.beta]\ncolumn = 'B'\n", "d.toml");
  CHECK_THROWS_WITH(apply_trace_description(table_from("time_s,B\n0,1\n"), dd),
                    Catch::Contains("no unit for column 'B'"));
  // Time unit from the description; scale must be > 0.
  auto dt = parse_trace_description(
      "[time]\ncolumn='t'\nunit='ms'\n[channels.beta]\ncolumn='x'\nunit='deg'\n", "d.toml");
  const auto t = apply_trace_description(table_from("t,x\n0,1\n20,2\n"), dt);
  CHECK(t.time()[1] == Approx(0.02).epsilon(1e-15));
  CHECK_THROWS_AS(parse_trace_description("[time]\nscale = -1\n", "d.toml"), InputError);
  CHECK_THROWS_AS(parse_trace_description("[channels.p]\ncolumn='P'\nsign = 2\n", "d.toml"),
                  InputError);
  CHECK_THROWS_AS(
      parse_trace_description("[channels.p]\ncolumn='P'\nconvention='standard'\n", "d.toml"),
      InputError);
}

TEST_CASE("trace description: the time column is found in any case", "[io][desc]") {
  struct Row {
    std::string description;  // TOML
    std::string header;       // CSV time header
  };
  const std::vector<Row> rows{
      {"", "time"},
      {"", "Time"},
      {"", "TIME"},
      {"", "T"},
      {"", "Time [s]"},
      {"", "TIME_s"},
      {"[time]\ncolumn = 'Time'\n", "TIME"},
      {"[time]\ncolumn = 'ZEIT'\n", "zeit"},
      {"[time]\ncolumn = 'Zeit [s]'\n", "ZEIT [s]"},
  };
  for (const auto& row : rows) {
    INFO(row.description << " / " << row.header);
    auto d = row.description.empty() ? default_trace_description()
                                     : parse_trace_description(row.description +
                                                                   "[channels.beta]\ncolumn = 'B'\n"
                                                                   "unit = 'deg'\n",
                                                               "d.toml");
    if (row.description.empty())
      apply_channel_map_overrides(d, {parse_channel_map_override("beta=B:deg")});
    std::vector<std::string> names{d.time.column};
    if (d.time.column == "time") names.emplace_back("t");
    const auto t = apply_trace_description(table_from(row.header + ",B\n0,1\n0.5,2\n", names), d);
    CHECK(t.time() == std::vector<double>{0.0, 0.5});
    CHECK(t.values("beta") == std::vector<double>{1.0, 2.0});
  }
}

TEST_CASE("trace description: IRIG time - decimal comma - an event column", "[io][desc]") {
  const auto d = read_trace_description_file(kData + "/traces/irig_example.toml");
  CHECK(d.time.format == CsvTimeFormat::irig);
  CHECK(d.decimal_separator == ',');
  const Trace t = read_described_trace(d);
  // 212:23:59:59.980 ... 213:00:00:00.010: 10 ms apart across midnight.
  REQUIRE(t.size() == 4);
  for (std::size_t i = 0; i < 4; ++i) CHECK(t.time()[i] == Approx(0.01 * i).margin(1e-12));
  CHECK(t.values("beta")[2] == 0.3);  // "0,30"
  CHECK(std::isnan(t.values("beta")[3]));
  CHECK(t.values("r")[0] == -0.5);
  CHECK(t.values("r")[3] == 0.125);
  CHECK(t.values("delta_r")[2] == 1.25);
  CHECK_FALSE(t.has("EVENT"));
  CHECK(t.channels().size() == 5);
  CHECK_THAT(t.metadata().at("note.text_columns"),
             Catch::Contains("'EVENT' ('EVT1' at line 5, 1 text field)"));
  CHECK_THAT(t.metadata().at("note.time_base"),
             Catch::Contains("IRIG time stamps (day of year:hh:mm:ss) in column 'IRIG': 0 s at "
                             "'212:23:59:59.980' (line 4)"));
  // "auto" (the default) finds the stamps too.
  auto automatic = d;
  automatic.time.format = CsvTimeFormat::automatic;
  CHECK(read_described_trace(automatic).time() == t.time());
}

TEST_CASE("trace description: ISO 8601 time through a description", "[io][desc]") {
  const auto d = parse_trace_description(
      "[time]\ncolumn = 'UTC'\nformat = 'iso8601'\n[channels.beta]\ncolumn = 'B'\nunit = 'deg'\n",
      "d.toml");
  const std::string path = "/tmp/fqcheck_io_desc_iso.csv";
  {
    std::ofstream out(path);
    out << "UTC,B\n2026-12-15T10:31:59.950Z,1\n2026-12-15T10:32:00.000Z,2\n"
           "2026-12-15T10:32:00.050Z,3\n";
  }
  const Trace t = read_described_trace(d, path);
  CHECK(t.time()[1] == Approx(0.05).margin(1e-12));
  CHECK(t.time()[2] == Approx(0.10).margin(1e-12));
  CHECK_THAT(t.metadata().at("note.time_base"), Catch::Contains("ISO 8601"));
}

TEST_CASE("trace description: text columns - mapped is an error - unmapped a note", "[io][desc]") {
  const std::string csv =
      "time_s,IRIG,EVENT,beta_deg,p_deg_s\n"
      "0,212:13:31:52.350,,1,0\n"
      "0.1,212:13:31:52.450,EVT1,2,0\n";
  // Unmapped, with the default description (keep_unmapped): not kept, named in a note.
  const auto t = apply_trace_description(table_from(csv), default_trace_description());
  CHECK(t.has("beta"));
  CHECK_FALSE(t.has("IRIG"));
  CHECK_FALSE(t.has("EVENT"));
  CHECK_THAT(t.metadata().at("note.text_columns"), Catch::Contains("'IRIG'"));
  CHECK_THAT(t.metadata().at("note.text_columns"), Catch::Contains("'EVENT'"));
  // Unmapped and dropped (keep_unmapped = false): still named.
  const auto dropped = apply_trace_description(
      table_from(csv), parse_trace_description("[channels.beta]\ncolumn = 'beta'\n", "d.toml"));
  CHECK_THAT(dropped.metadata().at("note.text_columns"), Catch::Contains("'EVENT'"));
  // A column of numbers with an event marker further down, unmapped: skipped with a note.
  const auto mixed = apply_trace_description(
      table_from("time_s,flag,beta_deg\n0,0,1\n0.1,EVT1,2\n"), default_trace_description());
  CHECK_FALSE(mixed.has("flag"));
  CHECK_THAT(mixed.metadata().at("note.text_columns"),
             Catch::Contains("'flag' (numbers with text: 'EVT1' at line 3"));
  // Mapped: an error at the first text field.
  struct Bad {
    std::string toml;
    long line, column;
    std::string key, message;
  };
  const std::vector<Bad> bad{
      {"[channels.p]\ncolumn = 'IRIG'\nunit = 'deg/s'\n", 2, 3, "IRIG",
       "column 'IRIG' holds text, not numbers: '212:13:31:52.350' is not a number (an IRIG time "
       "stamp) (channel p needs numbers)"},
      {"[channels.delta_a]\ncolumn = 'EVENT'\nunit = 'deg'\n", 3, 22, "EVENT",
       "'EVT1' is not a number (channel delta_a needs numbers)"},
  };
  for (const auto& b : bad) {
    INFO(b.toml);
    try {
      (void)apply_trace_description(table_from(csv), parse_trace_description(b.toml, "d.toml"));
      FAIL_CHECK("accepted");
    } catch (const InputError& e) {
      CHECK(e.where().file == "data.csv");
      CHECK(e.where().line == b.line);
      CHECK(e.where().column == b.column);
      CHECK(e.where().key == b.key);
      CHECK_THAT(e.message(), Catch::Contains(b.message));
    }
  }
}

TEST_CASE("trace description: no column maps to a known channel", "[io][desc]") {
  struct Row {
    std::string label;
    TraceDescription description;
    std::string expected;
  };
  const std::vector<Row> rows{
      {"default description", default_trace_description(), "the columns are time_s, ALT, CAS"},
      {"optional channels absent",
       parse_trace_description("[channels.beta]\ncolumn = 'BETA'\noptional = true\n", "d.toml"),
       "the description maps BETA, all optional and absent"},
      {"no channels", parse_trace_description("", "d.toml"), "no column maps to a known channel"},
  };
  for (const auto& row : rows) {
    INFO(row.label);
    try {
      (void)apply_trace_description(table_from("# x\ntime_s,ALT,CAS\n0,1,2\n"), row.description);
      FAIL_CHECK("accepted");
    } catch (const InputError& e) {
      CHECK(e.where().file == "data.csv");
      CHECK(e.where().line == 2);
      CHECK(e.where().column == 1);
      CHECK_THAT(e.message(), Catch::Contains(row.expected));
      CHECK_THAT(e.message(), Catch::Contains("--map NAME=COLUMN"));
    }
  }
}

TEST_CASE("trace description: time stamps refuse a time unit or scale", "[io][desc]") {
  const std::string csv = "time,beta_deg\n212:13:31:52.350,1\n212:13:31:52.360,2\n";
  // From the description (auto-detected stamps) and from --map.
  auto d = parse_trace_description("[time]\nunit = 'ms'\n", "d.toml");
  CHECK_THROWS_WITH(apply_trace_description(table_from(csv), d),
                    Catch::Contains("time unit 'ms' does not apply: column 'time' of data.csv "
                                    "holds IRIG time stamps"));
  auto m = default_trace_description();
  apply_channel_map_overrides(m, {parse_channel_map_override("time=time:ms")});
  try {
    (void)apply_trace_description(table_from(csv), m);
    FAIL("accepted");
  } catch (const InputError& e) {
    CHECK(e.where().file == "data.csv");
    CHECK(e.where().key == "--map time");
  }
  auto s = parse_trace_description("[time]\nscale = 2\n", "d.toml");
  CHECK_THROWS_WITH(apply_trace_description(table_from(csv), s),
                    Catch::Contains("time scale 2 does not apply"));
  // time.format = "number" refuses stamps while reading.
  const auto n = parse_trace_description("[time]\nformat = 'number'\n", "d.toml");
  const std::string path = "/tmp/fqcheck_io_desc_stamps.csv";
  {
    std::ofstream out(path);
    out << csv;
  }
  CHECK_THROWS_WITH(read_described_trace(n, path), Catch::Contains("(an IRIG time stamp)"));
}

TEST_CASE("trace description: csv.decimal", "[io][desc]") {
  const auto d =
      parse_trace_description("[csv]\ndecimal = ','\n[channels.beta]\ncolumn = 'B'\n", "d.toml");
  const std::string path = "/tmp/fqcheck_io_desc_comma.csv";
  struct Row {
    std::string text;
    long line, column;  // 0: accepted
    std::string message;
  };
  const std::vector<Row> rows{
      {"t;B [deg]\n0;1,5\n0,25;-2,75\n", 0, 0, ""},
      {"t,B [deg]\n0,1\n", 1, 1, "with ',' between the fields is ambiguous"},
      {"t;B [deg]\n0;1,5\n0,25;1.250\n", 3, 6, "a thousands separator or a decimal point?"},
  };
  for (const auto& row : rows) {
    INFO(row.text);
    {
      std::ofstream out(path);
      out << row.text;
    }
    if (row.line == 0) {
      const auto t = read_described_trace(d, path);
      CHECK(t.time() == std::vector<double>{0.0, 0.25});
      CHECK(t.values("beta") == std::vector<double>{1.5, -2.75});
      continue;
    }
    try {
      (void)read_described_trace(d, path);
      FAIL_CHECK("accepted");
    } catch (const InputError& e) {
      CHECK(e.where().file == path);
      CHECK(e.where().line == row.line);
      CHECK(e.where().column == row.column);
      CHECK_THAT(e.message(), Catch::Contains(row.message));
    }
  }
}
