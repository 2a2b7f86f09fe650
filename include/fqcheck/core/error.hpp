#pragma once
// Errors raised on bad user input (case, criteria, trace and description files, command
// lines). Every input error names where it happened: file, line, column and key or field,
// so that the command line can print one precise message and exit with status 2.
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

}  // namespace fqcheck
