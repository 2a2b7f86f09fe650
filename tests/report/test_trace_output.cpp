// Trace CSV output (report/trace_output.hpp): a plain CSV with a JSON sidecar by default, the
// commented form on request, atomic publication of the streamed file.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "fqcheck/io/csv.hpp"
#include "fqcheck/report/trace_output.hpp"
#include "sample_check_result.hpp"

using namespace fqcheck;
using namespace fqcheck::testing;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

Trace sample_trace() {
  std::vector<double> t, beta, p, count;
  for (int i = 0; i < 300; ++i) {
    t.push_back(i * 0.01);
    beta.push_back(std::sin(0.3 * i) / 7.0);
    p.push_back(i == 5 ? kNaN : std::exp(-0.01 * i) * 1e3 / 3.0);
    count.push_back(i % 3);
  }
  return Trace(t,
               {{"beta", "deg", beta},
                {"p", "deg/s", p},
                {"length", "ft", beta},
                {"count", "", count},
                {"ratio", "1", beta}},
               {{"maneuver", "rudder-doublet:5"}, {"note", "two\nlines, \"quoted\""}});
}

std::string read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string first_line(const std::string& text) {
  return text.substr(0, text.find('\n'));
}

std::set<std::string> names_in(const fs::path& dir) {
  std::set<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.insert(e.path().filename().string());
  return out;
}

// Same samples, names and units (metadata aside).
void check_same_samples(const Trace& a, const Trace& b) {
  REQUIRE(b.size() == a.size());
  CHECK(b.time() == a.time());
  REQUIRE(b.channels().size() == a.channels().size());
  for (std::size_t k = 0; k < a.channels().size(); ++k) {
    const auto& x = a.channels()[k];
    const auto& y = b.channels()[k];
    INFO(x.name);
    CHECK(y.name == x.name);
    CHECK(y.unit == x.unit);
    for (std::size_t i = 0; i < x.values.size(); ++i) {
      if (std::isnan(x.values[i])) {
        CHECK(std::isnan(y.values[i]));
      } else if (x.values[i] != y.values[i]) {
        FAIL_CHECK("sample " << i << ": " << x.values[i] << " != " << y.values[i]);
      }
    }
  }
}

report::TraceOutputOptions options(report::TraceMetadata m) {
  report::TraceOutputOptions o;
  o.metadata = m;
  o.tool_version = "9.9.9";
  o.extra_metadata = {{"case", "cases/x.toml"}, {"maneuver", "overridden"}};
  return o;
}

}  // namespace

TEST_CASE("trace output: the default is a plain CSV and a JSON sidecar beside it",
          "[report][trace]") {
  const auto dir = scratch_dir();
  const auto csv = dir / "sub" / "run.csv";  // the folder is created
  const Trace trace = sample_trace();
  const auto written =
      report::write_trace_files(trace, csv, options(report::TraceMetadata::sidecar));
  const auto sidecar = dir / "sub" / "run.csv.json";
  CHECK(written == std::vector<fs::path>{sidecar, csv});
  CHECK(report::trace_sidecar_path(csv) == sidecar);
  CHECK(names_in(dir / "sub") == std::set<std::string>{"run.csv", "run.csv.json"});

  const std::string text = read_all(csv);
  // header first: no comment lines anywhere
  CHECK(first_line(text) == "time_s,beta_deg,p_deg_s,length [ft],count,ratio [1]");
  CHECK(text.find('#') == std::string::npos);
  check_same_samples(trace, io::read_trace_csv_file(csv));

  const auto doc = json::parse(read_all(sidecar));
  CHECK(doc["schema"] == "fqcheck-trace-metadata/1");
  CHECK(doc["tool"] == json({{"name", "fqcheck"}, {"version", "9.9.9"}}));
  CHECK(doc["csv"]["file"] == "run.csv");
  CHECK(doc["csv"]["bytes"] == fs::file_size(csv));
  CHECK(doc["csv"]["rows"] == trace.size());
  CHECK(doc["csv"]["header_line"] == 1);
  CHECK(doc["csv"]["delimiter"] == ",");
  CHECK(doc["csv"]["missing_value"] == "NaN");
  // the columns, in CSV order, with their units
  REQUIRE(doc["columns"].size() == 6);
  std::string header;
  for (const auto& c : doc["columns"])
    header += (header.empty() ? "" : ",") + c["header"].get<std::string>();
  CHECK(header == first_line(text));
  CHECK(doc["columns"][0] == json({{"header", "time_s"}, {"name", "time"}, {"unit", "s"}}));
  CHECK(doc["columns"][2] == json({{"header", "p_deg_s"}, {"name", "p"}, {"unit", "deg/s"}}));
  CHECK(doc["columns"][4]["unit"] == "");
  // the trace's metadata, the caller's extra entries over it
  CHECK(doc["metadata"] == json({{"case", "cases/x.toml"},
                                 {"maneuver", "overridden"},
                                 {"note", "two\nlines, \"quoted\""}}));
  fs::remove_all(dir);
}

TEST_CASE("trace output: comments and none write no sidecar", "[report][trace]") {
  const auto dir = scratch_dir();
  const Trace trace = sample_trace();
  SECTION("comments: the metadata before the header, read back with the trace") {
    const auto csv = dir / "c.csv";
    const auto written =
        report::write_trace_files(trace, csv, options(report::TraceMetadata::comments));
    CHECK(written == std::vector<fs::path>{csv});
    CHECK(names_in(dir) == std::set<std::string>{"c.csv"});
    const std::string text = read_all(csv);
    CHECK_THAT(text, Catch::StartsWith("# fqcheck trace v1\n# case = cases/x.toml\n"));
    const Trace back = io::read_trace_csv_file(csv);
    check_same_samples(trace, back);
    CHECK(back.metadata().at("maneuver") == "overridden");
    CHECK(back.metadata().at("note") == "two\nlines, \"quoted\"");
  }
  SECTION("none: a plain CSV, nothing else") {
    const auto csv = dir / "n.csv";
    report::write_trace_files(trace, csv, options(report::TraceMetadata::none));
    CHECK(names_in(dir) == std::set<std::string>{"n.csv"});
    CHECK(first_line(read_all(csv)) == "time_s,beta_deg,p_deg_s,length [ft],count,ratio [1]");
  }
  fs::remove_all(dir);
}

TEST_CASE("trace output: a stream gets the plain CSV unless comments are asked for",
          "[report][trace]") {
  const Trace trace = sample_trace();
  std::ostringstream plain, commented;
  report::write_trace_stream(trace, plain, options(report::TraceMetadata::sidecar));
  report::write_trace_stream(trace, commented, options(report::TraceMetadata::comments));
  CHECK_THAT(plain.str(), Catch::StartsWith("time_s,beta_deg,"));
  CHECK(plain.str().find('#') == std::string::npos);
  CHECK_THAT(commented.str(), Catch::StartsWith("# fqcheck trace v1\n"));
  std::istringstream in(plain.str());
  check_same_samples(trace, io::read_trace_csv(in));
  std::ostringstream failed;
  failed.setstate(std::ios::badbit);
  CHECK_THROWS_AS(report::write_trace_stream(trace, failed, options(report::TraceMetadata::none)),
                  std::runtime_error);
}

TEST_CASE("trace output: a failed write publishes nothing and leaves no temporary",
          "[report][trace]") {
  const auto dir = scratch_dir();
  const auto csv = dir / "run.csv";
  write_text(csv, "previous\n");
  write_text(dir / "run.csv.json", "{\"previous\": true}\n");
  SECTION("an infinite sample late in the record") {
    auto t = sample_trace();
    std::vector<double> time = t.time(), beta(t.size(), 0.0);
    beta.back() = kInf;
    const Trace bad(time, {{"beta", "deg", beta}});
    CHECK_THROWS_AS(report::write_trace_files(bad, csv, options(report::TraceMetadata::sidecar)),
                    std::invalid_argument);
  }
  SECTION("a symlink where the sidecar goes") {
    fs::remove(dir / "run.csv.json");
    write_text(dir / "elsewhere.json", "keep\n");
    fs::create_symlink(dir / "elsewhere.json", dir / "run.csv.json");
    CHECK_THROWS_WITH(
        report::write_trace_files(sample_trace(), csv, options(report::TraceMetadata::sidecar)),
        Catch::Contains("refusing to replace symlink"));
    CHECK(read_all(dir / "elsewhere.json") == "keep\n");
    fs::remove(dir / "run.csv.json");
    write_text(dir / "run.csv.json", "{\"previous\": true}\n");
    fs::remove(dir / "elsewhere.json");
  }
  SECTION("a directory where the CSV goes") {
    fs::remove(csv);
    fs::create_directory(csv);
    CHECK_THROWS_WITH(
        report::write_trace_files(sample_trace(), csv, options(report::TraceMetadata::none)),
        Catch::Contains("refusing to replace directory"));
    fs::remove(csv);
    write_text(csv, "previous\n");
  }
  CHECK(read_all(csv) == "previous\n");
  CHECK(read_all(dir / "run.csv.json") == "{\"previous\": true}\n");
  CHECK(names_in(dir) == std::set<std::string>{"run.csv", "run.csv.json"});  // no .tmp. left
  fs::remove_all(dir);
}

TEST_CASE("trace output: metadata modes by name", "[report][trace]") {
  for (auto m : {report::TraceMetadata::sidecar, report::TraceMetadata::comments,
                 report::TraceMetadata::none}) {
    CHECK(report::parse_trace_metadata(report::trace_metadata_name(m)) == m);
  }
  CHECK(report::trace_metadata_name(report::TraceMetadata::sidecar) == "sidecar");
  CHECK_FALSE(report::parse_trace_metadata("json").has_value());
  CHECK_FALSE(report::parse_trace_metadata("").has_value());
}
