#include "fqcheck/cli/app.hpp"

#include <cstdio>

namespace fqcheck::cli {
int run(int, char**) {
  std::fputs("fqcheck: not yet implemented\n", stderr);
  return 2;
}
}  // namespace fqcheck::cli
