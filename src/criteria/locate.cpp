#include "fqcheck/criteria/locate.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>
#include <set>
#include <system_error>

#include "fqcheck/core/error.hpp"

// Set by the top-level CMakeLists.txt for this file only.
#ifndef FQCHECK_SOURCE_DATA_DIR
#error "FQCHECK_SOURCE_DATA_DIR (the source tree holding criteria/ and cases/) is not defined"
#endif
#ifndef FQCHECK_BUILD_DIR
#error "FQCHECK_BUILD_DIR (the top-level build tree) is not defined"
#endif
#ifndef FQCHECK_INSTALL_DATADIR
#error "FQCHECK_INSTALL_DATADIR (CMAKE_INSTALL_FULL_DATADIR) is not defined"
#endif
#ifndef FQCHECK_BINDIR_TO_DATADIR
#error "FQCHECK_BINDIR_TO_DATADIR (bin -> share, relative) is not defined"
#endif

namespace fqcheck::criteria {

namespace fs = std::filesystem;

namespace {

std::string_view kind_noun(DataKind kind) {
  return kind == DataKind::criteria ? "criteria file" : "case file";
}

// The running executable (Linux /proc/self/exe), or empty.
fs::path executable_path() {
  std::error_code ec;
  auto p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path{} : p;
}

fs::path normalized(const fs::path& p) {
  std::error_code ec;
  auto c = fs::weakly_canonical(p, ec);
  return (ec ? p : c).lexically_normal();
}

// Whether `p` is `dir` or inside it (both normalized).
bool is_inside(const fs::path& p, const fs::path& dir) {
  auto d = dir;
  if (!d.has_filename()) d = d.parent_path();  // "/a/b/" -> "/a/b"
  const auto [dir_end, p_end] = std::mismatch(d.begin(), d.end(), p.begin(), p.end());
  return dir_end == d.end();
}

bool is_file(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

std::string join_names(const std::vector<std::string>& names) {
  if (names.empty()) return "none";
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

std::string describe_search_path(const std::vector<SearchDirectory>& dirs) {
  std::string out;
  for (const auto& d : dirs) {
    out += fmt::format("{}{} ({})", out.empty() ? "" : ", ", d.path.string(), d.origin);
  }
  return out.empty() ? "nowhere" : out;
}

}  // namespace

std::string_view data_kind_directory(DataKind kind) {
  return kind == DataKind::criteria ? "criteria" : "cases";
}

std::vector<SearchDirectory> data_search_path(DataKind kind) {
  const fs::path sub{data_kind_directory(kind)};
  std::vector<SearchDirectory> dirs;
  if (const char* env = std::getenv("FQCHECK_DATA_DIR"); env != nullptr && *env != '\0') {
    dirs.push_back({fs::path(env) / sub, "$FQCHECK_DATA_DIR"});
  }
  const auto exe = executable_path();
  const bool in_build_tree =
      !exe.empty() && is_inside(normalized(exe), normalized(FQCHECK_BUILD_DIR));
  if (in_build_tree) {
    dirs.push_back({fs::path(FQCHECK_SOURCE_DATA_DIR) / sub, "source tree"});
  } else if (!exe.empty()) {
    dirs.push_back({normalized(exe.parent_path() / FQCHECK_BINDIR_TO_DATADIR / "fqcheck" / sub),
                    "installation, relative to the executable"});
  }
  dirs.push_back({fs::path(FQCHECK_INSTALL_DATADIR) / "fqcheck" / sub, "installation"});

  std::vector<SearchDirectory> unique;
  for (auto& d : dirs) {
    const auto key = normalized(d.path);
    const bool seen = std::any_of(unique.begin(), unique.end(), [&](const SearchDirectory& u) {
      return normalized(u.path) == key;
    });
    if (!seen) unique.push_back(std::move(d));
  }
  return unique;
}

std::vector<std::string> known_data_names(DataKind kind) {
  std::set<std::string> names;
  for (const auto& d : data_search_path(kind)) {
    std::error_code ec;
    for (fs::directory_iterator it(d.path, ec), end; !ec && it != end; it.increment(ec)) {
      const auto& p = it->path();
      if (p.extension() == ".toml" && is_file(p)) names.insert(p.stem().string());
    }
  }
  return {names.begin(), names.end()};
}

fs::path locate_data_file(DataKind kind, std::string_view name_or_path) {
  const std::string arg(name_or_path);
  const SourceLocation where{arg, 0, 0, ""};
  if (arg.empty()) throw InputError(where, fmt::format("empty {} name", kind_noun(kind)));
  if (arg.find('\0') != std::string::npos) {
    throw InputError(where, fmt::format("{} name contains a NUL character", kind_noun(kind)));
  }
  const fs::path given(arg);
  std::error_code ec;
  const auto st = fs::status(given, ec);
  if (fs::is_directory(st)) {
    throw InputError(where, fmt::format("is a directory, not a {}", kind_noun(kind)));
  }
  // An existing file, or one whose status cannot be read (permission denied, ...): the
  // loader opens it and reports the system's reason.
  if (fs::exists(st) || (ec && st.type() != fs::file_type::not_found)) return given;
  const auto known = [&] {
    return fmt::format("known {} (by name): {}", data_kind_directory(kind),
                       join_names(known_data_names(kind)));
  };
  if (arg.find('/') != std::string::npos) {
    throw InputError(where,
                     fmt::format("cannot open {}: no such file; {}", kind_noun(kind), known()));
  }
  const std::string file = given.extension() == ".toml" ? arg : arg + ".toml";
  const auto dirs = data_search_path(kind);
  for (const auto& d : dirs) {
    if (const auto candidate = d.path / file; is_file(candidate)) return candidate;
  }
  // "cannot open ...": the words of the loaders' message for a file that is not there.
  throw InputError(where, fmt::format("cannot open {0}: no such file here, nor a {0} of that "
                                      "name: looked for {1} in {2}; {3}",
                                      kind_noun(kind), file, describe_search_path(dirs), known()));
}

fs::path locate_criteria(std::string_view name_or_path) {
  return locate_data_file(DataKind::criteria, name_or_path);
}

fs::path locate_case(std::string_view name_or_path) {
  return locate_data_file(DataKind::cases, name_or_path);
}

}  // namespace fqcheck::criteria
