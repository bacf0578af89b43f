// Pieces every subcommand shares: diagnostics output options, search paths, atomic writes.
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "compiler/diagnostics/diagnostic.h"
#include "dictionary/loader.h"

namespace mien::cli {

// The project's version (CMake's PROJECT_VERSION), as --version and SARIF logs give it.
inline constexpr const char* kMienVersion = MIEN_VERSION;

// --diagnostics-format, --color, --stdlib and -I, registered on a subcommand.
struct CommonOptions {
  std::string diagnostics_format = "text";
  std::string color = "auto";
  std::string stdlib_dir;
  std::vector<std::string> include_dirs;

  void Register(CLI::App& app, bool with_search = true);
  ModuleSearchPath Search() const;
};

// The standard library folder, by priority: `option` (--stdlib) when not empty, else $MIEN_STDLIB,
// else ../share/mien/stdlib beside the executable (an installed mien uses the stdlib installed
// with it), else the source tree's stdlib/ this binary was built from.
std::string ResolveStdlibDir(const std::string& option);

// Prints the collected diagnostics to stderr in the chosen format.
void PrintDiagnostics(const Diagnostics& diagnostics, const CommonOptions& options);

// Writes `contents` to `path` through a temporary file in the same folder and a rename, so a
// reader never sees a half-written file and a failure leaves any previous file untouched.
// On failure returns false and sets `error`.
bool WriteFileAtomically(const std::string& path, const std::string& contents, std::string& error);

// A Makefile-style depfile (Ninja and Make read it): "target: file..." with spaces, '#' and '$'
// escaped, one file per continuation line.
std::string DepfileText(const std::string& target, const std::vector<std::string>& files);

}  // namespace mien::cli
