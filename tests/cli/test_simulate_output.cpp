// What `fqcheck simulate` writes: a plain CSV (header first) that the usual tools load as is,
// its metadata in FILE.json beside --csv FILE, nothing but the CSV on standard output, the
// CSV streamed to disk (the text never held whole), and `analyze` reading it back.
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_support.hpp"
#include "fqcheck/io/csv.hpp"

using namespace fqcheck::testing;
namespace fs = std::filesystem;

namespace {

std::string q(const fs::path& p) {
  return "'" + p.string() + "'";
}

// A fresh folder per process (tests of other build folders may run at the same time).
fs::path own_temp_dir(const std::string& name) {
  return fresh_temp_dir(name + "-" + std::to_string(::getpid()));
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) out.push_back(line);
  return out;
}

std::vector<std::string> split_commas(const std::string& line) {
  std::vector<std::string> out(1);
  for (char c : line) {
    if (c == ',') {
      out.emplace_back();
    } else {
      out.back() += c;
    }
  }
  return out;
}

const std::string kSimulate =
    "simulate cases/mc135.toml --condition cruise1 --config sas --maneuver rudder_doublet_5 ";

// Runs a python3 snippet on `file`; exit status and output.
RunResult python(const std::string& code, const fs::path& file) {
  const fs::path script = file.parent_path() / "check.py";
  std::ofstream(script) << code;
  const std::string cmd = "/usr/bin/python3 " + q(script) + " " + q(file) + " 2>&1";
  RunResult r;
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  const int s = ::pclose(p);
  r.status = WIFEXITED(s) ? WEXITSTATUS(s) : -1;
  return r;
}

bool python_has(const std::string& module) {
  return std::system(("/usr/bin/python3 -c 'import " + module + "' > /dev/null 2>&1").c_str()) == 0;
}

}  // namespace

TEST_CASE("simulate --csv writes a plain CSV and its metadata in FILE.json", "[cli][simulate]") {
  const auto dir = own_temp_dir("simulate-sidecar");
  const auto csv = dir / "doublet.csv";
  const auto r = run_fqcheck(kSimulate + "--csv " + q(csv));
  INFO(r.out);
  REQUIRE(r.status == 0);
  const auto sidecar = dir / "doublet.csv.json";
  CHECK_THAT(r.out, Catch::Contains("wrote " + sidecar.string()));
  CHECK_THAT(r.out, Catch::Contains("wrote " + csv.string()));

  const auto lines = lines_of(read_file(csv));
  REQUIRE(lines.size() > 100);
  CHECK_THAT(lines.front(), Catch::StartsWith("time_s,beta_deg,p_deg_s,r_deg_s,phi_deg,"));
  for (const auto& l : lines) {
    if (!l.empty() && l.front() == '#') FAIL("a comment line in the CSV: " << l);
  }
  const auto header = split_commas(lines.front());
  for (const auto& l : lines) REQUIRE(split_commas(l).size() == header.size());

  const auto doc = nlohmann::json::parse(read_file(sidecar));
  CHECK(doc["schema"] == "fqcheck-trace-metadata/1");
  CHECK(doc["csv"]["file"] == "doublet.csv");
  CHECK(doc["csv"]["rows"] == lines.size() - 1);
  CHECK(doc["csv"]["bytes"] == fs::file_size(csv));
  REQUIRE(doc["columns"].size() == header.size());
  for (std::size_t k = 0; k < header.size(); ++k) CHECK(doc["columns"][k]["header"] == header[k]);
  const auto& meta = doc["metadata"];
  CHECK(meta["case"] == "cases/mc135.toml");
  CHECK(meta["condition"] == "cruise1");
  CHECK(meta["configuration"] == "sas");
  CHECK(meta.contains("integrator"));
  CHECK(meta.contains("sample_rate_hz"));
  CHECK_FALSE(meta.contains("parameter_override.K_A"));
  // nothing else in the folder: no temporaries left
  std::size_t entries = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    (void)e;
    ++entries;
  }
  CHECK(entries == 2);
  fs::remove_all(dir);
}

TEST_CASE("simulate records its --set overrides in the sidecar", "[cli][simulate]") {
  const auto dir = own_temp_dir("simulate-set");
  const auto csv = dir / "s.csv";
  const auto r =
      run_fqcheck(kSimulate + "--duration 2 --set K_A=125 --set K_F=0.25 --csv " + q(csv));
  INFO(r.out);
  REQUIRE(r.status == 0);
  const auto meta = nlohmann::json::parse(read_file(dir / "s.csv.json"))["metadata"];
  CHECK(meta["parameter_override.K_A"] == "125");
  CHECK(meta["parameter_override.K_F"] == "0.25");
  fs::remove_all(dir);
}

TEST_CASE("simulate to standard output writes the plain CSV alone", "[cli][simulate]") {
  const auto r = run_fqcheck(kSimulate + "--duration 2");
  REQUIRE(r.status == 0);
  CHECK_THAT(r.out, Catch::StartsWith("time_s,beta_deg,"));
  CHECK(r.out.find('#') == std::string::npos);
  std::istringstream in(r.out);
  const auto trace = fqcheck::io::read_trace_csv(in);
  CHECK(trace.size() == 201);
}

TEST_CASE("the simulate CSV loads in csv.DictReader and numpy and pandas", "[cli][simulate]") {
  const auto dir = own_temp_dir("simulate-python");
  const auto csv = dir / "d.csv";
  REQUIRE(run_fqcheck(kSimulate + "--duration 5 --csv " + q(csv)).status == 0);
  const auto header = split_commas(lines_of(read_file(csv)).front());
  const std::string columns = std::to_string(header.size());

  // The standard library's reader: the header is the first line, every row complete.
  const auto dict = python(
      "import csv, sys\n"
      "rows = list(csv.DictReader(open(sys.argv[1], newline='')))\n"
      "print(len(rows), len(rows[0]))\n"
      "assert all(None not in r and all(v != '' for v in r.values()) for r in rows)\n"
      "assert rows[0]['time_s'] == '0' and 'beta_deg' in rows[0]\n",
      csv);
  INFO(dict.out);
  CHECK(dict.status == 0);
  CHECK(dict.out == "501 " + columns + "\n");

  // numpy.genfromtxt(names=True): names from the header, every value a number.
  {
    INFO("numpy is needed (Debian package python3-numpy)");
    REQUIRE(python_has("numpy"));
    const auto np = python(
        "import numpy, sys\n"
        "a = numpy.genfromtxt(sys.argv[1], delimiter=',', names=True)\n"
        "assert not any(numpy.isnan(a[n]).any() for n in a.dtype.names)\n"
        "print(a.shape[0], len(a.dtype.names), a['time_s'][-1], a.dtype.names[1])\n",
        csv);
    INFO(np.out);
    CHECK(np.status == 0);
    CHECK(np.out == "501 " + columns + " 5.0 beta_deg\n");
  }

  if (python_has("pandas")) {
    const auto pd = python(
        "import pandas, sys\n"
        "d = pandas.read_csv(sys.argv[1])\n"
        "assert d.notna().all().all()\n"
        "print(d.shape[0], d.shape[1], d.columns[0], d['time_s'].iloc[-1])\n",
        csv);
    INFO(pd.out);
    CHECK(pd.status == 0);
    CHECK(pd.out == "501 " + columns + " time_s 5.0\n");
  } else {
    WARN("pandas.read_csv not tried: python3 has no pandas (Debian package python3-pandas)");
  }
  fs::remove_all(dir);
}

TEST_CASE("analyze reads what simulate writes with the same channels and units",
          "[cli][simulate]") {
  const auto dir = own_temp_dir("simulate-analyze");
  const auto csv = dir / "doublet.csv";
  REQUIRE(run_fqcheck(kSimulate + "--start 3 --csv " + q(csv)).status == 0);
  const auto trace = fqcheck::io::read_trace_csv_file(csv);
  const std::pair<const char*, const char*> expected[] = {
      {"beta", "deg"},  {"p", "deg/s"},     {"r", "deg/s"},     {"phi", "deg"},
      {"ay", "ft/s^2"}, {"delta_a", "deg"}, {"delta_r", "deg"}, {"delta_r_sas", "deg"}};
  for (const auto& [name, unit] : expected) {
    INFO(name);
    REQUIRE(trace.has(name));
    CHECK(trace.channel(name).unit == unit);
  }
  CHECK_FALSE(trace.metadata().contains("time_unit_assumed"));  // time_s: the unit is given
  const auto r = run_fqcheck("analyze " + q(csv) + " --json " + q(dir / "a.json"));
  INFO(r.out);
  CHECK(r.status == 0);  // measurements only
  CHECK_THAT(r.out, Catch::Contains("rudder-doublet"));
  CHECK_THAT(r.out, Catch::Contains("dutch_roll_damping_ratio="));
  fs::remove_all(dir);
}

TEST_CASE("simulate streams the CSV: peak memory stays below the size of the text",
          "[cli][simulate]") {
  // 200 s at 1 kHz: about 65 MB of CSV for 32 MB of samples. Building the text in memory (and
  // copying it into the file write) needs at least twice the text; streaming needs the samples.
  const auto dir = own_temp_dir("simulate-stream");
  const auto csv = dir / "long.csv";
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    if (::chdir(FQCHECK_SOURCE_DIR) != 0) ::_exit(127);
    const int null = ::open("/dev/null", O_WRONLY);
    if (null >= 0) {
      ::dup2(null, 1);
      ::dup2(null, 2);
    }
    const std::string out = csv.string();
    ::execl(FQCHECK_BINARY, FQCHECK_BINARY, "simulate", "cases/mc135.toml", "--condition",
            "cruise1", "--config", "sas", "--maneuver", "aileron-step:1", "--duration", "200",
            "--rate", "1000", "--csv", out.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  int status = 0;
  struct rusage usage {};
  REQUIRE(::wait4(pid, &status, 0, &usage) == pid);
  REQUIRE(WIFEXITED(status));
  REQUIRE(WEXITSTATUS(status) == 0);
  const double text_bytes = static_cast<double>(fs::file_size(csv));
  const double peak_bytes = static_cast<double>(usage.ru_maxrss) * 1024.0;  // KiB on Linux
  INFO("CSV " << text_bytes / 1048576 << " MiB, peak RSS " << peak_bytes / 1048576 << " MiB");
  REQUIRE(text_bytes > 50e6);
#if defined(__SANITIZE_ADDRESS__)
  // AddressSanitizer's shadow memory and quarantine inflate the RSS (258 MiB for a 66-MiB
  // CSV): the bound is a property of the Release program, checked by the plain suite.
  WARN("peak-memory bound not checked under AddressSanitizer (scripts/asan.sh)");
#else
  CHECK(peak_bytes < 1.6 * text_bytes);
#endif
  fs::remove_all(dir);
}

TEST_CASE("simulate flies a case's plan entry sized to the airplane as check does",
          "[cli][simulate]") {
  // cases/navion.toml's aileron_pulse_2: 2 deg for 3 roll-mode time constants. The Navion's
  // published 1/T_R = 8.435 1/s (Teper Tables X-G/X-H): the pulse ends at 3 / 8.435 = 0.356 s
  // (fqcheck's roll root is within 0.1 % of it).
  const auto dir = own_temp_dir("simulate-sized");
  const auto csv = dir / "pulse.csv";
  const auto r = run_fqcheck(
      "simulate cases/navion.toml --condition cruise --config basic --maneuver aileron_pulse_2 "
      "--csv " +
      q(csv));
  INFO(r.out);
  REQUIRE(r.status == 0);
  const auto trace = fqcheck::io::read_trace_csv_file(csv);
  const auto& t = trace.time();
  const auto& da = trace.values("delta_a");
  const double end = 3.0 / 8.435;
  std::size_t on = 0, off = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] > 0.005 && t[i] < end * 0.99) {
      CHECK(da[i] == Approx(2.0));
      ++on;
    }
    if (t[i] > end * 1.01) {
      CHECK(da[i] == Approx(0.0).margin(1e-12));
      ++off;
    }
  }
  CHECK(on > 20);
  CHECK(off > 100);
  fs::remove_all(dir);
}

TEST_CASE("simulate --metadata comments and none keep the metadata out of a sidecar",
          "[cli][simulate]") {
  const auto dir = own_temp_dir("simulate-metadata");
  const auto commented = dir / "c.csv";
  auto r = run_fqcheck(kSimulate + "--duration 2 --metadata comments --csv " + q(commented));
  INFO(r.out);
  REQUIRE(r.status == 0);
  CHECK_FALSE(fs::exists(dir / "c.csv.json"));
  CHECK_THAT(read_file(commented), Catch::StartsWith("# fqcheck trace v1\n"));
  const auto back = fqcheck::io::read_trace_csv_file(commented);
  CHECK(back.metadata().at("condition") == "cruise1");
  CHECK(back.metadata().at("configuration") == "sas");
  r = run_fqcheck(kSimulate + "--duration 2 --metadata none --csv " + q(dir / "n.csv"));
  REQUIRE(r.status == 0);
  CHECK_FALSE(fs::exists(dir / "n.csv.json"));
  CHECK_THAT(read_file(dir / "n.csv"), Catch::StartsWith("time_s,"));
  r = run_fqcheck(kSimulate + "--duration 2 --metadata comments");  // standard output
  REQUIRE(r.status == 0);
  CHECK_THAT(r.out, Catch::StartsWith("# fqcheck trace v1\n"));
  r = run_fqcheck(kSimulate + "--metadata json --csv " + q(dir / "x.csv"));
  CHECK(r.status == 2);
  CHECK_THAT(r.out, Catch::Contains("--metadata: unknown metadata mode 'json'"));
  CHECK_FALSE(fs::exists(dir / "x.csv"));
  CHECK_THAT(run_fqcheck("simulate --help").out, Catch::Contains("FILE.json"));
  fs::remove_all(dir);
}
