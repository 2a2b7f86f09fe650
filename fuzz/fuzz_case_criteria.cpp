// libFuzzer target: the case-file and criteria loaders. Any input must either load or raise
// fqcheck::InputError (a located, user-facing error); anything else (a crash, a sanitizer
// report, another exception type) is a finding.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fqcheck/core/error.hpp"
#include "fqcheck/criteria/loader.hpp"
#include "fqcheck/io/case_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    (void)fqcheck::parse_case(text, "fuzz.toml");
  } catch (const fqcheck::InputError&) {
  }
  try {
    (void)fqcheck::criteria::parse_criteria(text, "fuzz.toml");
  } catch (const fqcheck::InputError&) {
  }
  return 0;
}
