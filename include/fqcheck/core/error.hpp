#pragma once
// Errors raised on bad user input (case, criteria, trace and description files, command
// lines). Every input error names where it happened: file, line, column and key or field,
// so that the command line can print one precise message and exit with status 2.
//
// The command line (cli/app.hpp) maps exceptions to exit statuses: InputError and IoError
// are the user's to fix (2); any other exception is an internal or numerical failure (3), so
// a check that user input can reach must throw InputError, not std::invalid_argument.
#include <stdexcept>
#include <string>

namespace fqcheck {

struct SourceLocation {
  std::string file;  // path as given by the user; empty when not from a file
  long line = 0;     // 1-based; 0 when unknown
  long column = 0;   // 1-based; 0 when unknown
  std::string key;   // dotted key or field/column name; empty when not applicable
};

// "file:line:column: key: message" (missing parts are left out).
std::string format_location(const SourceLocation& where);

class InputError : public std::runtime_error {
 public:
  InputError(SourceLocation where, const std::string& message);
  const SourceLocation& where() const noexcept { return where_; }
  const std::string& message() const noexcept { return message_; }

 private:
  SourceLocation where_;
  std::string message_;
};

// A numerical method failed on a model it accepted (an eigenvalue iteration that does not
// converge, a simulation that makes no progress). Not the user's input error as far as the
// checks can tell: exit status 3, reported as an internal error.
class NumericalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The operating system refused to read or write a file the user named (permission denied,
// disk full, read-only file system, ...). The message names the path and the reason. Not a
// defect of the input nor of fqcheck: exit status 2, like an input error.
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace fqcheck
