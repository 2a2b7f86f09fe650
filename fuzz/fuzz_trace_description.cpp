// libFuzzer target: a trace description (TOML) either parses or throws InputError; a parsed
// description applied to a small fixed CSV table either gives a Trace or throws InputError.
// Any other exception, crash or sanitizer report is a bug.
#include <cstdint>
#include <sstream>
#include <string>
#include <string_view>

#include "fqcheck/core/error.hpp"
#include "fqcheck/io/csv.hpp"
#include "fqcheck/io/trace_description.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  fqcheck::io::TraceDescription d;
  try {
    d = fqcheck::io::parse_trace_description(text, "fuzz.toml");
  } catch (const fqcheck::InputError&) {
    return 0;
  }
  std::istringstream csv(
      "TIME;BETA;P;AIL;RUD\nms;rad;deg/s;deg;\n0;0.1;1;0;0\n100;0.2;2;5;1\n200;NA;3;5;-1\n");
  fqcheck::io::CsvReadOptions options;
  options.time_column_names = {d.time.column};
  try {
    auto table = fqcheck::io::read_csv(csv, options);
    (void)fqcheck::io::apply_trace_description(std::move(table), d);
  } catch (const fqcheck::InputError&) {
  }
  return 0;
}
