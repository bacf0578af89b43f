#include "compiler/driver/compile.h"

#include <cmath>
#include <filesystem>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include <fmt/format.h>

#include "compiler/codegen/codegen.h"
#include "compiler/rules/rules.h"
#include "compiler/sema/instances.h"
#include "compiler/sema/resolve.h"
#include "compiler/sema/structure.h"
#include "compiler/syntax/parse.h"
#include "compiler/timing/timing.h"
#ifdef MIEN_HAVE_ESPEAK
#include "compiler/speech/speech.h"
#endif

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

// Times the words by espeak-ng (filling the result's speech) or, when that is not wanted or not
// possible, by the text model.
std::vector<TimedWord> TimeBySpeech(const Script& script, const ScriptSettings& settings, const CompileOptions& options,
                                    Diagnostics& diagnostics, CompileResult& result) {
  result.timing_source = "text";
  if (options.speech == SpeechSource::Text) return TimeByTextModel(script.speech, settings.rate);
#ifdef MIEN_HAVE_ESPEAK
  bool has_words = false;
  for (const SpeechToken& t : script.speech) has_words = has_words || t.kind == SpeechToken::Kind::Word;
  if (!has_words) return {};
  SpeechVoice voice;
  voice.name = options.voice.empty() ? settings.speech_voice : options.voice;
  voice.name_range = options.voice.empty() ? settings.speech_voice_range : SourceRange{};
  voice.words_per_minute = options.words_per_minute > 0 ? options.words_per_minute : settings.speech_wpm;
  voice.lead_in = std::isfinite(settings.rate.lead_in) ? settings.rate.lead_in : SpeechRate{}.lead_in;
  voice.turn_pause = std::isfinite(settings.rate.turn_pause) ? settings.rate.turn_pause : SpeechRate{}.turn_pause;
  // Auto falls back to the text model when espeak-ng cannot start, with a warning instead of its error.
  Diagnostics speech_diagnostics(diagnostics.sources());
  SpeechSynthesis speech = SynthesizeSpeech(script.speech, voice, speech_diagnostics);
  for (const Diagnostic& d : speech_diagnostics.all()) {
    bool fallback = options.speech == SpeechSource::Auto && d.kind == DiagKind::SpeechUnavailable;
    Diagnostic& copy = fallback ? diagnostics.Emit(DiagKind::SpeechFallback, d.range, d.message + "; the text model timed the words")
                                : diagnostics.Emit(d.kind, d.range, d.message);
    copy.path = d.path;
  }
  if (!speech.ok) return TimeByTextModel(script.speech, settings.rate);
  result.timing_source = "espeak";
  result.speech = std::move(speech.samples);
  result.speech_sample_rate = speech.sample_rate;
  return std::move(speech.words);
#else
  if (options.speech == SpeechSource::Espeak)
    diagnostics.Emit(DiagKind::SpeechUnavailable, SourceRange{},
                     "this build of mien has no espeak-ng (install libespeak-ng-dev and rebuild); use --speech text");
  return TimeByTextModel(script.speech, settings.rate);
#endif
}

std::vector<TimedWord> TimeWords(const Script& script, const ScriptSettings& settings, const CompileOptions& options,
                                 const std::string& script_path, SourceManager& sources, Diagnostics& diagnostics,
                                 CompileResult& result) {
  std::vector<std::string>& files_read = result.files_read;
  if (settings.timing_file.empty()) return TimeBySpeech(script, settings, options, diagnostics, result);
  result.timing_source = "file";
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

const char* SpeechSourceName(SpeechSource source) {
  switch (source) {
    case SpeechSource::Auto: return "auto";
    case SpeechSource::Text: return "text";
    case SpeechSource::Espeak: return "espeak";
  }
  return "auto";
}

bool ParseSpeechSource(const std::string& name, SpeechSource& source) {
  for (SpeechSource s : {SpeechSource::Auto, SpeechSource::Text, SpeechSource::Espeak}) {
    if (name == SpeechSourceName(s)) {
      source = s;
      return true;
    }
  }
  return false;
}

bool SpeechBuiltIn() {
#ifdef MIEN_HAVE_ESPEAK
  return true;
#else
  return false;
#endif
}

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
  std::vector<TimedWord> words = TimeWords(script, settings, options, path, sources, diagnostics, result);
  std::vector<Instance> instances = MakeInstances(bound, words, dictionary.dictionary, diagnostics);
  std::vector<WordPosition> positions = AnalyzeStructure(script);
  CheckGrammar(RuleInput{script, instances, words, positions, dictionary.dictionary, settings}, diagnostics);
  result.timeline = Codegen(script, instances, words, settings, &sources.file(file));
  result.timeline.timing = result.timing_source;
  result.produced = true;
  return result;
}

void KeepFreedMemoryForReuse() {
#if defined(__GLIBC__)
  // By default glibc trims the heap's free top and moves its mmap threshold with each large free;
  // after a big parse that returns the pages, and the next parse faults them in again (2,422
  // faults per 1 MB compile, as much CPU as the passes themselves on a VM). Fixed thresholds: the
  // top is trimmed only beyond 512 MiB, blocks from 32 MiB (glibc's maximum) are mmapped.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
#endif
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
