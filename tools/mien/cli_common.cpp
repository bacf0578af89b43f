#include "cli_common.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>

#include <fmt/format.h>

#include "mien/base/render.h"
#include "mien/base/sarif.h"
#include "mien/base/file_io.h"
#include "mien/dictionary/stdlib_image.h"

namespace mien::cli {

void CommonOptions::Register(CLI::App& app, bool with_search) {
  app.add_option("--diagnostics-format", diagnostics_format, "How diagnostics are printed")
      ->check(CLI::IsMember({"text", "json", "sarif"}))
      ->capture_default_str();
  app.add_option("--color", color, "Colour diagnostics")
      ->check(CLI::IsMember({"auto", "always", "never"}))
      ->capture_default_str();
  if (with_search) {
    app.add_option("--stdlib", stdlib_dir,
                   "Folder of the standard library (default: $MIEN_STDLIB, the installed one, the source tree's)");
    app.add_option("-I,--include", include_dirs, "Extra folders where @import finds modules");
    app.add_option("--allow-path", allowed_dirs,
                   "A folder outside the project that the script's @import and @timing may read (repeatable)");
  }
}

ModuleSearchPath CommonOptions::Search() const {
  ModuleSearchPath search;
  search.stdlib_dir = ResolveStdlibDir(stdlib_dir);
  search.dirs = include_dirs;
  search.allowed_dirs = allowed_dirs;
  // Each process would otherwise parse and check the stdlib again (docs/stdlib.md).
  search.stdlib_image = DefaultStdlibImagePath(search.stdlib_dir);
  return search;
}

void SpeechOptions::Register(CLI::App& app) {
  app.add_option("--speech", speech, "Word timing without a timing file: auto (espeak-ng when built in), text, espeak")
      ->check(CLI::IsMember({"auto", "text", "espeak"}))
      ->capture_default_str();
  app.add_option("--voice", voice, "espeak-ng voice (overrides @set speech.voice; default en-us)");
  app.add_option("--wpm", wpm, "espeak-ng words per minute (overrides @set speech.wpm; default 175)")
      ->check(CLI::Range(80, 450));
  app.add_flag("--no-visemes", no_visemes,
               "No speech channels: the speech moves no mouth (overrides @set speech.visemes; docs/visemes.md)");
}

void SpeechOptions::Apply(CompileOptions& options) const {
  ParseSpeechSource(speech, options.speech);
  options.voice = voice;
  options.words_per_minute = wpm;
  options.visemes = !no_visemes;
}

CompileOptions ScriptCompileOptions(const CommonOptions& common, const SpeechOptions& speech,
                                    const std::string& project_file, const std::string& timing_file, double fps) {
  CompileOptions options;
  options.search = common.Search();
  options.project_file = project_file;
  if (fps > 0) options.fps = fps;
  options.timing_file = timing_file;
  speech.Apply(options);
  return options;
}

int Fail(const Diagnostics& diagnostics, const CommonOptions& options) {
  PrintDiagnostics(diagnostics, options);
  return kExitInputError;
}

int Usage(Diagnostics& diagnostics, const CommonOptions& options, const std::string& what, const std::string& message) {
  diagnostics.EmitForPath(DiagKind::RuntimeBadOption, what, message);
  PrintDiagnostics(diagnostics, options);
  return kExitUsage;
}

void PrintDiagnostics(const Diagnostics& diagnostics, const CommonOptions& options) {
  if (options.diagnostics_format == "json") {
    std::cerr << RenderJson(diagnostics);
    return;
  }
  if (options.diagnostics_format == "sarif") {
    std::cerr << RenderSarif(diagnostics, kMienVersion);
    return;
  }
  RenderOptions render;
  render.color = options.color == "always" ||
                 (options.color == "auto" && isatty(STDERR_FILENO) && std::getenv("NO_COLOR") == nullptr);
  std::cerr << RenderText(diagnostics, render);
}

CLI::Validator FiniteRange(double min, double max) {
  const std::string range = fmt::format("[{} - {}]", min, max);
  return CLI::Validator(
      [min, max, range](std::string& text) -> std::string {
        double value = 0;
        if (!CLI::detail::lexical_cast(text, value) || !std::isfinite(value) || value < min || value > max)
          return "Value " + text + " not in range " + range + " (a finite number)";
        return "";
      },
      "FLOAT in " + range);
}

namespace {

// Why `path` cannot appear in a depfile, or "" when it can. Make and Ninja agree on escaping
// ' ', '#' and '$' and on nothing else: a newline or another control character ends the rule or
// starts a recipe line (an import named "x\n\techo PWNED" would run a command under make), and
// Make reads a ':' as a rule separator where Ninja keeps it, so no spelling reads back the same.
std::string DepfileRefusal(const std::string& path) {
  if (path.empty()) return "an empty name";
  for (size_t i = 0; i < path.size(); ++i) {
    unsigned char c = static_cast<unsigned char>(path[i]);
    if (c < 0x20 || c == 0x7F) return fmt::format("the control character 0x{:02X}", c);
    if (c == ':') return "a ':'";
    // Make and Ninja read backslashes before a space or '#' (and before the separator after the
    // name) differently: tested with both, no spelling reads back the same.
    if (c == '\\' && (i + 1 == path.size() || path[i + 1] == ' ' || path[i + 1] == '#'))
      return "a backslash before a space, a '#' or the end of the name";
  }
  return "";
}

// ' ' and '#' get a backslash and '$' becomes "$$": both tools read the name back as it was
// (DepfileRefusal keeps out the backslashes they would read differently).
std::string DepfileEscape(const std::string& path) {
  std::string out;
  for (char c : path) {
    if (c == ' ' || c == '#') out += '\\';
    if (c == '$') out += '$';
    out += c;
  }
  return out;
}

}  // namespace

std::optional<std::string> DepfileText(const std::string& target, const std::vector<std::string>& files,
                                       std::string& error) {
  auto refused = [&error](const std::string& path) {
    std::string why = DepfileRefusal(path);
    if (!why.empty())
      error = fmt::format("the path '{}' has {}, which a depfile cannot hold for both Make and Ninja", path, why);
    return !why.empty();
  };
  if (refused(target)) return std::nullopt;
  std::string text = DepfileEscape(target) + ":";
  for (const std::string& f : files) {
    if (refused(f)) return std::nullopt;
    text += " \\\n  " + DepfileEscape(f);
  }
  return text + "\n";
}

bool WriteDepfile(const std::string& depfile, const std::string& target, const std::vector<std::string>& files,
                  Diagnostics& diagnostics) {
  std::string error;
  std::optional<std::string> text = DepfileText(target, files, error);
  if (!text) {
    diagnostics.EmitForPath(DiagKind::OutputNotWritable, depfile, error);
    return false;
  }
  if (WriteFileAtomically(depfile, *text, error)) return true;
  diagnostics.EmitForPath(DiagKind::OutputNotWritable, depfile, error);
  return false;
}

bool CheckOutputs(const std::vector<OutputArg>& outputs, const std::vector<std::string>& inputs,
                  Diagnostics& diagnostics) {
  bool ok = true;
  for (size_t i = 0; i < outputs.size(); ++i) {
    const OutputArg& out = outputs[i];
    if (out.path.empty() || out.path == "-" || IsWrittenThrough(out.path)) continue;
    bool clash = false;
    for (const std::string& input : inputs) {
      if (input.empty() || input == "-" || !SameFile(out.path, input)) continue;
      diagnostics.EmitForPath(
          DiagKind::OutputClobbersInput, out.path,
          fmt::format("{} {} is also an input of this run ({}); it is not replaced", out.option, out.path, input));
      clash = true;
      break;
    }
    for (size_t j = 0; !clash && j < i; ++j) {
      const OutputArg& other = outputs[j];
      if (other.path.empty() || other.path == "-" || !SameFile(out.path, other.path)) continue;
      diagnostics.EmitForPath(DiagKind::OutputClobbersInput, out.path,
                              fmt::format("{} {} is the same file as {} {}; a run writes each file once", out.option,
                                          out.path, other.option, other.path));
      clash = true;
    }
    ok = ok && !clash;
  }
  return ok;
}

std::vector<std::string> SourcePaths(const SourceManager& sources) {
  std::vector<std::string> paths;
  for (int i = 0; i < sources.size(); ++i) paths.push_back(sources.file(static_cast<FileId>(i)).path());
  return paths;
}

}  // namespace mien::cli
