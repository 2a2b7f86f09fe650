// libFuzzer target: the CSV reader must either return a table or throw InputError, never
// crash, hang or throw anything else; whatever it accepts must survive write_trace_csv ->
// read_trace_csv exactly (names, units, values bit for bit, NaN as NaN).
#include <cmath>
#include <cstdint>
#include <cstring>
#include <sstream>
#include <string>

#include "fqcheck/core/error.hpp"
#include "fqcheck/io/csv.hpp"

namespace {
bool same(double a, double b) {
  if (std::isnan(a)) return std::isnan(b);
  return std::memcmp(&a, &b, sizeof a) == 0;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  fqcheck::io::CsvReadOptions options;
  options.source_name = "fuzz.csv";
  options.max_line_bytes = 4096;  // exercise the line cap
  options.size_hint_bytes = size;
  fqcheck::Trace trace;
  try {
    trace = fqcheck::io::read_trace_csv(in, options);
  } catch (const fqcheck::InputError&) {
    return 0;
  }
  std::stringstream io;
  fqcheck::io::write_trace_csv(trace, io);
  fqcheck::io::CsvReadOptions again;
  again.max_line_bytes = std::size_t{1} << 24;
  const auto back = fqcheck::io::read_trace_csv(io, again);  // must not throw
  if (back.size() != trace.size() || back.channels().size() != trace.channels().size()) {
    __builtin_trap();
  }
  for (std::size_t i = 0; i < trace.size(); ++i) {
    if (!same(trace.time()[i], back.time()[i])) __builtin_trap();
  }
  for (std::size_t k = 0; k < trace.channels().size(); ++k) {
    const auto& a = trace.channels()[k];
    const auto& b = back.channels()[k];
    if (a.name != b.name || a.unit != b.unit) __builtin_trap();
    for (std::size_t i = 0; i < a.values.size(); ++i) {
      if (!same(a.values[i], b.values[i])) __builtin_trap();
    }
  }
  return 0;
}
