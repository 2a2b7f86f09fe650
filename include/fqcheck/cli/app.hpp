#pragma once
// The fqcheck command line: subcommands modal, simulate, check, analyze (and `help [COMMAND]`).
//
// Exit statuses (ExitStatus): 0 success (all gated requirements pass); 1 a gated requirement
// fails or is indeterminate (check, analyze); 2 usage or input error: a command-line parse
// error, an unknown command or option (answered with the nearest known name), InputError
// (located in the file or option), IoError and std::filesystem::filesystem_error (the system
// refused to read or write a path the user named); 3 internal or numerical failure: any other
// exception (a bug: the message asks to report it) and std::bad_alloc (out of memory).
#include <cstddef>
#include <exception>
#include <iosfwd>
#include <string>
#include <string_view>
#include <vector>

namespace fqcheck::cli {

enum class ExitStatus : int { pass = 0, gate_failed = 1, bad_input = 2, internal_error = 3 };

// Runs the command line; returns the exit status. Messages go to std::cerr, results to
// std::cout (so that an in-process caller, such as the fuzz target, can redirect both).
int run(int argc, char** argv);

// Prints the message for an exception that escaped a command to `err` and returns its exit
// status (see above).
int report_exception(std::exception_ptr e, std::ostream& err);

// Optimal-string-alignment distance (insertions, deletions, substitutions and transpositions
// of adjacent characters, each 1), for "did you mean" answers.
std::size_t edit_distance(std::string_view a, std::string_view b);

// The candidate nearest to `word`: within distance 1 for words of up to 4 characters, 2 for
// longer ones, or one that `word` (3 characters or more) is a prefix of; ties go to the first
// candidate. Empty when none is near.
std::string nearest_name(std::string_view word, const std::vector<std::string>& candidates);

}  // namespace fqcheck::cli
