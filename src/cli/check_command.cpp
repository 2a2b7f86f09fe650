#include "fqcheck/cli/commands.hpp"
#include "fqcheck/core/error.hpp"

namespace fqcheck::cli {
int run_check(const CheckArgs&) {
  throw InputError({"", 0, 0, "check"}, "not implemented yet");
}
int run_analyze(const AnalyzeArgs&) {
  throw InputError({"", 0, 0, "analyze"}, "not implemented yet");
}
}  // namespace fqcheck::cli
