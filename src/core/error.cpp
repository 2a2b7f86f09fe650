#include "fqcheck/core/error.hpp"

#include <fmt/format.h>

namespace fqcheck {

std::string format_location(const SourceLocation& where) {
  std::string out;
  if (!where.file.empty()) {
    out += where.file;
    if (where.line > 0) {
      out += fmt::format(":{}", where.line);
      if (where.column > 0) out += fmt::format(":{}", where.column);
    }
    out += ": ";
  } else if (where.line > 0) {
    out += fmt::format("line {}", where.line);
    if (where.column > 0) out += fmt::format(", column {}", where.column);
    out += ": ";
  }
  if (!where.key.empty()) out += where.key + ": ";
  return out;
}

InputError::InputError(SourceLocation where, const std::string& message)
    : std::runtime_error(format_location(where) + message),
      where_(std::move(where)),
      message_(message) {}

}  // namespace fqcheck
