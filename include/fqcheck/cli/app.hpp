#pragma once
// The fqcheck command line: subcommands modal, simulate, check, analyze.
// Exit codes: 0 success (all gated requirements pass), 1 a gated requirement fails or is
// indeterminate (check/analyze), 2 usage or input error.
namespace fqcheck::cli {
int run(int argc, char** argv);
}
