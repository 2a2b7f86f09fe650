// libFuzzer target: the recorded-data pipeline after the CSV reader (issue 16): whatever
// read_trace_csv accepts goes through conditioning, segmentation, the measurements and the
// MIL-F-8785C rule engine (evaluation::analyze_recorded). It must return or throw InputError
// (bad data, located); any other exception, a crash, a hang or a sanitizer report is a bug.
// The resampling budget is lowered so that absurd time stamps are refused quickly.
#include <cstdint>
#include <sstream>
#include <string>

#include "fqcheck/core/error.hpp"
#include "fqcheck/criteria/loader.hpp"
#include "fqcheck/evaluation/recorded.hpp"
#include "fqcheck/io/csv.hpp"

namespace {
const fqcheck::criteria::Criteria& criteria() {
  static const auto c = fqcheck::criteria::load_criteria(std::string(FQCHECK_SOURCE_DIR) +
                                                         "/criteria/mil-f-8785c.toml");
  return c;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  fqcheck::io::CsvReadOptions options;
  options.source_name = "fuzz.csv";
  options.max_line_bytes = 4096;
  options.size_hint_bytes = size;
  fqcheck::Trace trace;
  try {
    trace = fqcheck::io::read_trace_csv(in, options);
  } catch (const fqcheck::InputError&) {
    return 0;
  }
  fqcheck::evaluation::RecordedOptions ro;
  ro.conditioning.max_samples = 2e5;
  try {
    (void)fqcheck::evaluation::analyze_recorded(trace, "fuzz.csv", &criteria(), ro);
  } catch (const fqcheck::InputError&) {
  }
  return 0;
}
