#include "fqcheck/cli/app.hpp"

int main(int argc, char** argv) {
  return fqcheck::cli::run(argc, argv);
}
