#include "compiler/driver/compile.h"

#include <filesystem>

#include <fmt/format.h>

#include "compiler/codegen/codegen.h"
#include "compiler/rules/rules.h"
#include "compiler/sema/instances.h"
#include "compiler/sema/resolve.h"
#include "compiler/sema/structure.h"
#include "compiler/syntax/parse.h"
#include "compiler/timing/timing.h"

namespace fs = std::filesystem;

namespace mien {
namespace {

// The nearest mien.project in the script's folder or above it; empty if none.
std::string FindProjectFile(const std::string& script_path) {
  std::error_code ec;
  fs::path dir = fs::absolute(fs::path(script_path), ec).parent_path();
  for (int depth = 0; depth < 64 && !dir.empty(); ++depth) {
    fs::path candidate = dir / "mien.project";
    if (fs::is_regular_file(candidate, ec)) return candidate.string();
    if (dir == dir.parent_path()) break;
    dir = dir.parent_path();
  }
  return "";
}

void ApplyProjectFile(const std::string& path, ScriptSettings& settings, SourceManager& sources, Diagnostics& diagnostics,
                      std::vector<std::string>& files_read) {
  std::string text;
  std::string why;
  if (!ReadFile(path, text, &why)) {
    diagnostics.EmitForPath(DiagKind::FileNotReadable, path, "cannot read the project file: " + why);
    return;
  }
  files_read.push_back(path);
  FileId file = sources.Add(path, std::move(text));
  Script project = Parse(file, diagnostics);
  ReadSettings(project, settings, diagnostics, /*allow_definitions=*/false);
}

// "# mien: ignore CODE" pragmas become line silences in the policy.
void ApplyPragmas(const Script& script, Diagnostics& diagnostics) {
  for (const Pragma& pragma : script.pragmas) {
    for (const std::string& code : pragma.codes) {
      const DiagKindInfo* info = FindDiagKind(code);
      if (!info) {
        diagnostics.Emit(DiagKind::UnknownRule, pragma.range, fmt::format("'# mien: ignore' names no diagnostic '{}'", code));
        continue;
      }
      diagnostics.policy().SilenceLine(script.file, pragma.line, info->kind);
    }
  }
}

std::vector<TimedWord> TimeWords(const Script& script, const ScriptSettings& settings, const std::string& script_path,
                                 SourceManager& sources, Diagnostics& diagnostics, std::vector<std::string>& files_read) {
  if (settings.timing_file.empty()) return TimeByTextModel(script.speech, settings.rate);
  fs::path path = settings.timing_file;
  if (path.is_relative() && settings.timing_range.valid()) path = fs::path(script_path).parent_path() / path;
  WordTimingFile file;
  files_read.push_back(path.string());
  if (!LoadWordTimingFile(path.string(), sources, diagnostics, file)) {
    return TimeByTextModel(script.speech, settings.rate);
  }
  WordAlignment alignment = AlignWords(script.speech, file.words, settings.rate);
  if (!alignment.missing.empty()) {
    std::vector<const SpeechToken*> word_tokens;
    for (const SpeechToken& t : script.speech) {
      if (t.kind == SpeechToken::Kind::Word) word_tokens.push_back(&t);
    }
    const SpeechToken* first = word_tokens[static_cast<size_t>(alignment.missing.front())];
    std::string list;
    for (size_t i = 0; i < alignment.missing.size() && i < 5; ++i) {
      list += (i ? ", " : "") + ("'" + word_tokens[static_cast<size_t>(alignment.missing[i])]->text + "'");
    }
    if (alignment.missing.size() > 5) list += fmt::format(" and {} more", alignment.missing.size() - 5);
    diagnostics.Emit(DiagKind::TimingWordMissing, first->range,
                     fmt::format("{} script word{} not found in {} ({}); {} interpolated", alignment.missing.size(),
                                 alignment.missing.size() == 1 ? " is" : "s are",
                                 path.filename().string(), list,
                                 alignment.missing.size() == 1 ? "its time is" : "their times are"));
  }
  if (!alignment.extra.empty()) {
    diagnostics.Emit(DiagKind::TimingExtraWords, settings.timing_range.valid() ? settings.timing_range : SourceRange{},
                     fmt::format("{} has {} word{} the script does not", path.filename().string(), alignment.extra.size(),
                                 alignment.extra.size() == 1 ? "" : "s"));
  }
  return alignment.times;
}

}  // namespace

CompileResult CompileText(const std::string& path, std::string text, const CompileOptions& options,
                          SourceManager& sources, Diagnostics& diagnostics) {
  CompileResult result;
  result.files_read.push_back(path);
  FileId file = sources.Add(path, std::move(text));
  Script script = Parse(file, diagnostics);
  if (script.parse_failed) return result;

  ScriptSettings settings;
  std::string project = options.project_file;
  if (project.empty() && options.find_project) project = FindProjectFile(path);
  if (!project.empty()) ApplyProjectFile(project, settings, sources, diagnostics, result.files_read);
  ReadSettings(script, settings, diagnostics);
  for (const auto& [name, severity] : options.rules) {
    const DiagKindInfo* info = FindDiagKind(name);
    if (!info) continue;  // The command line validated these.
    Severity s = severity == "off" ? Severity::Ignored : severity == "note" ? Severity::Note
               : severity == "warning" ? Severity::Warning : Severity::Error;
    diagnostics.policy().SetSeverity(info->kind, s);
  }
  if (options.fps) settings.fps = *options.fps;
  if (!options.timing_file.empty()) {
    settings.timing_file = fs::absolute(options.timing_file).string();
    settings.timing_range = SourceRange{};
  }
  ApplyPragmas(script, diagnostics);

  LoadResult dictionary = LoadDictionaryFor(script, path, sources, diagnostics, options.search);
  result.files_read.insert(result.files_read.end(), dictionary.files_read.begin(), dictionary.files_read.end());
  if (!script.has_dialogue && script.emblems.empty() && script.directives.empty()) {
    diagnostics.Emit(DiagKind::EmptyInput, SourceRange{file, 0, 0}, "the script is empty");
  }

  BoundScript bound = Resolve(script, dictionary.dictionary, diagnostics);
  std::vector<TimedWord> words = TimeWords(script, settings, path, sources, diagnostics, result.files_read);
  std::vector<Instance> instances = MakeInstances(bound, words, dictionary.dictionary, diagnostics);
  std::vector<WordPosition> positions = AnalyzeStructure(script);
  CheckGrammar(RuleInput{script, instances, words, positions, dictionary.dictionary, settings}, diagnostics);
  result.timeline = Codegen(script, instances, words, settings, &sources.file(file));
  result.produced = true;
  return result;
}

CompileResult CompileFile(const std::string& path, const CompileOptions& options, SourceManager& sources,
                          Diagnostics& diagnostics) {
  std::string text;
  const size_t limit = ParseLimits{}.max_bytes;
  ReadError error = ReadFileLimited(path, text, limit);
  if (error == ReadError::TooLarge) {
    diagnostics.EmitForPath(DiagKind::InputTooLarge, path, fmt::format("the script is larger than {} bytes, the limit", limit));
    return {};
  }
  if (error != ReadError::None) {
    diagnostics.EmitForPath(DiagKind::FileNotReadable, path, "cannot read the script: " + ReadErrorText(error, limit));
    return {};
  }
  return CompileText(path, std::move(text), options, sources, diagnostics);
}

}  // namespace mien
