#pragma once
// Finding the shipped criteria and case files by name, so that `--criteria mil-f-8785c` and
// `fqcheck check mc135` work from any directory, in the build tree and installed alike.
//
// locate_criteria(arg) / locate_case(arg):
//  1. `arg` names an existing file (relative to the working directory or absolute): that
//     path, unchanged. An existing directory is an InputError.
//  2. `arg` contains a '/' but names nothing: InputError ("no such ... file").
//  3. Otherwise `arg` is a bare name, with or without ".toml" (`mil-f-8785c`,
//     `mil-f-8785c.toml`): the first `<dir>/<name>.toml` that is a file, for <dir> in
//     data_search_path(kind), in this order:
//       $FQCHECK_DATA_DIR/<kind>             if the variable is set and not empty
//       <source tree>/<kind>                 only for a program run from fqcheck's build
//                                            tree (the running executable is inside it)
//       <exe dir>/../share/fqcheck/<kind>    an installation moved as a whole (the layout
//                                            `cmake --install` writes: bin/, share/)
//       <CMAKE_INSTALL_FULL_DATADIR>/fqcheck/<kind>   the configured installation prefix
//     where <kind> is "criteria" or "cases". Not found: InputError naming the argument, the
//     directories looked in and the names found there ("known criteria (by name):
//     mil-f-8785a, ..."). Messages start "cannot open criteria file" / "cannot open case
//     file", as the loaders' do for a missing file.
// The returned path is ready for criteria::load_criteria / fqcheck::load_case.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace fqcheck::criteria {

enum class DataKind { criteria, cases };

// "criteria" or "cases": the subdirectory of a data directory.
std::string_view data_kind_directory(DataKind kind);

struct SearchDirectory {
  std::filesystem::path path;  // may not exist
  std::string origin;          // "$FQCHECK_DATA_DIR", "source tree", "installation", ...
};

// The directories searched for a bare name, in order, duplicates removed.
std::vector<SearchDirectory> data_search_path(DataKind kind);

// The stems of the *.toml files in those directories, sorted, each once.
std::vector<std::string> known_data_names(DataKind kind);

// Throws fqcheck::InputError (core/error.hpp) as described above.
std::filesystem::path locate_data_file(DataKind kind, std::string_view name_or_path);
std::filesystem::path locate_criteria(std::string_view name_or_path);
std::filesystem::path locate_case(std::string_view name_or_path);

}  // namespace fqcheck::criteria
