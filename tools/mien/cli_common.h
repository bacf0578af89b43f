// Pieces every subcommand shares: diagnostics output options, search paths, atomic writes.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "mien/base/diagnostic.h"
#include "mien/base/file_io.h"
#include "mien/compiler/compile.h"
#include "mien/dictionary/loader.h"
#include "command.h"

namespace mien::cli {

// The project's version (CMake's PROJECT_VERSION), as --version and SARIF logs give it.
inline constexpr const char* kMienVersion = MIEN_VERSION;

// --diagnostics-format, --color, --stdlib and -I, registered on a subcommand.
struct CommonOptions {
  std::string diagnostics_format = "text";
  std::string color = "auto";
  std::string stdlib_dir;
  std::vector<std::string> include_dirs;
  std::vector<std::string> allowed_dirs;  // --allow-path

  void Register(CLI::App& app, bool with_search = true);
  ModuleSearchPath Search() const;
};

// --speech, --voice, --wpm and --no-visemes, shared by compile and lint: how words are timed
// without a file, and whether the speech moves the mouth.
struct SpeechOptions {
  std::string speech = "auto";
  std::string voice;
  int wpm = 0;
  bool no_visemes = false;

  void Register(CLI::App& app);
  // Puts the choice into the compiler's options.
  void Apply(CompileOptions& options) const;
};

// The compiler's options from what every compiling command (compile, lint, preview) takes: the
// search path, --project, --fps (0: the script's @fps), --timing and the speech options.
CompileOptions ScriptCompileOptions(const CommonOptions& common, const SpeechOptions& speech,
                                    const std::string& project_file, const std::string& timing_file, double fps = 0);

// Prints the diagnostics and returns kExitInputError: the end of a command that failed on its input.
int Fail(const Diagnostics& diagnostics, const CommonOptions& options);
// Emits RuntimeBadOption for `what` with `message`, prints the diagnostics and returns kExitUsage.
int Usage(Diagnostics& diagnostics, const CommonOptions& options, const std::string& what, const std::string& message);

// CLI::Range for a floating-point option that also refuses NaN and infinities: CLI::Range lets
// "nan" through (every comparison with it is false), and `--fps nan` was silently 30 fps.
CLI::Validator FiniteRange(double min, double max);

// Prints the collected diagnostics to stderr in the chosen format.
void PrintDiagnostics(const Diagnostics& diagnostics, const CommonOptions& options);

// A Makefile-style depfile (Ninja and Make read it): "target: file..." one file per continuation
// line. ' ' and '#' get a backslash, '$' becomes "$$": both tools read every such name back as it
// was. A name they cannot both read (a control character such as a newline or tab, a ':', or a
// backslash before a space, a '#' or the end of the name) is refused: nullopt, with `error`
// naming it.
std::optional<std::string> DepfileText(const std::string& target, const std::vector<std::string>& files,
                                       std::string& error);

// Writes the depfile for `target` listing `files` to `depfile` (E0701 when a name cannot be
// written in a depfile or the file cannot be written); false on failure.
bool WriteDepfile(const std::string& depfile, const std::string& target, const std::vector<std::string>& files,
                  Diagnostics& diagnostics);

// One output of a run: the option that names it and its path (empty when not asked for).
struct OutputArg {
  std::string option;
  std::string path;
};

// Refuses outputs that would replace one of the run's inputs or each other: E0704 for each such
// output, naming both files, and false. Standard output ("-"), devices and FIFOs (written
// through, never replaced) and empty paths are not compared. Call it before writing anything.
bool CheckOutputs(const std::vector<OutputArg>& outputs, const std::vector<std::string>& inputs,
                  Diagnostics& diagnostics);
// The path of every file registered in `sources` (everything the run has read so far), for
// CheckOutputs' inputs.
std::vector<std::string> SourcePaths(const SourceManager& sources);

}  // namespace mien::cli
