#include "mien/compiler/compile.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include <fmt/format.h>

#include "mien/compiler/codegen.h"
#include "mien/compiler/rules.h"
#include "mien/compiler/instances.h"
#include "mien/compiler/resolve.h"
#include "mien/compiler/structure.h"
#include "mien/syntax/parse.h"
#include "mien/timing/timing.h"
#include "mien/timing/visemes.h"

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

void ApplyProjectFile(const std::string& path, ScriptSettings& settings, SourceManager& sources,
                      Diagnostics& diagnostics, std::vector<std::string>& files_read) {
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
        diagnostics.Emit(DiagKind::UnknownRule, pragma.range,
                         fmt::format("'# mien: ignore' names no diagnostic '{}'", code));
        continue;
      }
      if (!IsRelaxable(*info)) {
        // An input error leaves something out of the timeline (an unknown emblem has no AUs);
        // silencing it would write a timeline that silently lacks what the line asks for.
        diagnostics.Emit(DiagKind::BadDirectiveValue, pragma.range,
                         fmt::format("'# mien: ignore {}' cannot silence {} ({}): it is an input error, and the "
                                     "timeline would silently lack what the line asks for; fix the line instead",
                                     code, info->code, info->slug));
        continue;
      }
      diagnostics.policy().SilenceLine(script.file, pragma.line, info->kind);
    }
  }
}

// The timing pass's request from the script's settings and the command line's overrides. A
// timing file named in the script is relative to the script's folder.
TimingRequest MakeTimingRequest(const ScriptSettings& settings, const CompileOptions& options,
                                const std::string& script_path) {
  TimingRequest request;
  request.rate = settings.rate;
  request.source = options.speech;
  request.voice = options.voice.empty() ? settings.speech_voice : options.voice;
  request.voice_range = options.voice.empty() ? settings.speech_voice_range : SourceRange{};
  request.words_per_minute = options.words_per_minute > 0 ? options.words_per_minute : settings.speech_wpm;
  if (!settings.timing_file.empty()) {
    fs::path path = settings.timing_file;
    if (path.is_relative() && settings.timing_range.valid()) path = fs::path(script_path).parent_path() / path;
    request.timing_file = path.string();
    request.timing_range = settings.timing_range;
  }
  return request;
}

// A timing file the script names (not the command line's) must lie where the script may read
// (ScriptPathPolicy); otherwise it is not read at all, and the error says why.
void ConfineTimingFile(TimingRequest& request, const ModuleSearchPath& search, const std::string& script_path,
                       Diagnostics& diagnostics) {
  if (request.timing_file.empty() || !request.timing_range.valid()) return;
  if (ScriptPathPolicy(search, script_path).Allows(request.timing_file)) return;
  diagnostics.Emit(DiagKind::PathNotAllowed, request.timing_range,
                   fmt::format("the timing file '{}' is outside the folders a script may read (its project, the "
                               "stdlib and the -I folders); allow its folder with --allow-path DIR, or pass it "
                               "with --timing",
                               fs::path(request.timing_file).filename().string()));
  request.timing_file.clear();
}

// With an @import a script gets only what it imports. When it then names an entry of the
// standard library that is not loaded, the stdlib is read (once, quietly) so the resolver can say
// so instead of proposing some other name.
struct StdlibHint {
  LoadResult stdlib;
  ResolveHints hints;
};

void PrepareStdlibHint(const Script& script, const Dictionary& dictionary, const CompileOptions& options,
                       StdlibHint& out) {
  const auto& modules = dictionary.modules();
  if (std::find(modules.begin(), modules.end(), "stdlib") != modules.end()) return;
  const Directive* import = nullptr;
  for (const Directive& d : script.directives) {
    if (d.name == "import") {
      import = &d;
      break;
    }
  }
  if (!import) return;
  bool unknown = false;
  for (const EmblemUse& use : script.emblems) {
    for (const ValueToken& ref : use.refs) {
      if (ref.kind == ValueToken::Kind::Ident && !dictionary.Lookup(ref.text) && !IsPauseName(ref.text)) unknown = true;
    }
  }
  if (!unknown) return;
  SourceManager sources;
  Diagnostics quiet(sources);
  out.stdlib = LoadModules({"stdlib"}, sources, quiet, options.search);
  if (quiet.has_errors()) return;
  out.hints.unloaded_stdlib = &out.stdlib.dictionary;
  out.hints.import_range = import->range;
}

// Silent beats ([pause 2s]) lengthen the silence before the next word: every later word moves, and
// espeak-ng's audio gets the same silence inserted, so sound and timeline stay together. A timing
// file's words are fixed to its recording, so there a beat cannot move them (PauseIgnored).
void ApplyPauses(const BoundScript& bound, TimedSpeech& speech, Diagnostics& diagnostics) {
  std::vector<TimedWord>& words = speech.words;
  for (const BoundEmblem& be : bound.emblems) {
    if (be.pause <= 0) continue;
    size_t first = static_cast<size_t>(be.use->words_before);
    if (speech.source == "file") {
      diagnostics.Emit(DiagKind::PauseIgnored, be.use->range,
                       "the words are timed by a timing file, whose recording a beat cannot lengthen; this pause "
                       "is ignored");
      continue;
    }
    if (first >= words.size()) continue;  // Nothing is spoken after it.
    if (!speech.audio.empty() && speech.sample_rate > 0) {
      double before = first > 0 ? words[first - 1].end : 0.0;
      double at = (before + words[first].start) / 2;
      size_t sample = std::min(speech.audio.size(), static_cast<size_t>(std::max(0.0, at) * speech.sample_rate));
      size_t count = static_cast<size_t>(be.pause * speech.sample_rate + 0.5);
      speech.audio.insert(speech.audio.begin() + static_cast<std::ptrdiff_t>(sample), count, int16_t{0});
    }
    for (size_t w = first; w < words.size(); ++w) {
      words[w].start += be.pause;
      words[w].end += be.pause;
    }
    for (TimedPhone& p : speech.phones)
      if (p.word >= static_cast<int>(first)) {
        p.start += be.pause;
        p.end += be.pause;
      }
  }
}

// Offset of 1-based (line, column) in `text`, clamped to its end.
uint32_t OffsetOf(const std::string& text, int line, int column) {
  size_t offset = 0;
  for (int l = 1; l < line && offset < text.size(); ++l) {
    size_t eol = text.find('\n', offset);
    offset = eol == std::string::npos ? text.size() : eol + 1;
  }
  offset = std::min(text.size(), offset + static_cast<size_t>(std::max(0, column - 1)));
  return static_cast<uint32_t>(offset);
}

// The viseme table of the stdlib folder the dictionary uses; its problems as located E0410s.
bool LoadVisemes(const std::string& stdlib_dir, SourceManager& sources, Diagnostics& diagnostics,
                 std::vector<std::string>& files_read, VisemeTable& table) {
  const std::string paths[2] = {stdlib_dir + "/visemes.csv", stdlib_dir + "/viseme_phones.csv"};
  std::string texts[2];
  for (int i = 0; i < 2; ++i) {
    files_read.push_back(paths[i]);
    ReadError read = ReadFileLimited(paths[i], texts[i], kMaxVisemeTableBytes);
    if (read != ReadError::None) {
      diagnostics.EmitForPath(DiagKind::VisemeTableError, paths[i],
                              "cannot read the viseme table: " + ReadErrorText(read, kMaxVisemeTableBytes) +
                                  " (--no-visemes compiles without it)");
      return false;
    }
  }
  VisemeTableError error;
  if (ParseVisemeTable(texts[0], texts[1], table, error, paths[0], paths[1])) return true;
  const int which = error.file == paths[0] ? 0 : 1;
  const uint32_t at = OffsetOf(texts[which], error.line, error.column);
  FileId id = sources.Add(paths[which], std::move(texts[which]));
  diagnostics.Emit(DiagKind::VisemeTableError, SourceRange{id, at, at + 1}, error.message);
  return false;
}

// What the speech rules need of the speech: each bilabial's time and speaker, and the speech's AUs.
SpeechForRules MouthForRules(const Script& script, const std::vector<TimedPhone>& phones, const std::string& alphabet,
                             const VisemeTable& table) {
  SpeechForRules mouth;
  for (size_t p = 0; p < table.parameters.size(); ++p)
    if (table.AuOf(p) > 0) mouth.aus.insert(table.AuOf(p));
  PhoneVisemes lookup(table, alphabet);
  for (const TimedPhone& phone : phones) {
    const int v = lookup(phone.name);
    if (v < 0 || !table.visemes[static_cast<size_t>(v)].closure) continue;
    if (phone.word < 0 || static_cast<size_t>(phone.word) >= script.word_turn.size()) continue;
    const size_t turn = static_cast<size_t>(script.word_turn[static_cast<size_t>(phone.word)]);
    mouth.bilabials.push_back({phone.start, phone.end, script.turn_speaker[turn], phone.word});
  }
  return mouth;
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
    Severity s = Severity::Error;
    ParseSeverity(severity, s);  // The command line validated these too.
    diagnostics.policy().SetSeverity(info->kind, s);
  }
  if (options.fps) settings.fps = *options.fps;
  if (!options.timing_file.empty()) {
    settings.timing_file = fs::absolute(options.timing_file).string();
    settings.timing_range = SourceRange{};
  }
  ApplyPragmas(script, diagnostics);

  ModuleSearchPath search = options.search;
  if (search.project_dir.empty() && !project.empty()) search.project_dir = fs::path(project).parent_path().string();
  LoadResult dictionary = LoadDictionaryFor(script, path, sources, diagnostics, search);
  result.files_read.insert(result.files_read.end(), dictionary.files_read.begin(), dictionary.files_read.end());
  if (!script.has_dialogue && script.emblems.empty() && script.directives.empty()) {
    diagnostics.Emit(DiagKind::EmptyInput, SourceRange{file, 0, 0}, "the script is empty");
  }

  StdlibHint hint;
  PrepareStdlibHint(script, dictionary.dictionary, options, hint);
  BoundScript bound = Resolve(script, dictionary.dictionary, diagnostics, hint.hints);
  TimingRequest timing = MakeTimingRequest(settings, options, path);
  ConfineTimingFile(timing, search, path, diagnostics);
  TimedSpeech speech = TimeWords(script.speech, timing, sources, diagnostics);
  ApplyPauses(bound, speech, diagnostics);
  result.files_read.insert(result.files_read.end(), speech.files_read.begin(), speech.files_read.end());
  result.speech = std::move(speech.audio);
  result.speech_sample_rate = speech.sample_rate;
  const std::vector<TimedWord>& words = speech.words;
  std::vector<Instance> instances = MakeInstances(bound, words, dictionary.dictionary, diagnostics);
  std::vector<WordPosition> positions = AnalyzeStructure(script);
  // The viseme table is read before the rules, which judge the expressions against the mouth of
  // the speech (W0510, W0511).
  VisemeTable table;
  const bool visemes =
      options.visemes && settings.visemes && !speech.phones.empty() &&
      LoadVisemes(ResolveStdlibDir(options.search.stdlib_dir), sources, diagnostics, result.files_read, table);
  SpeechForRules mouth;
  if (visemes) mouth = MouthForRules(script, speech.phones, speech.phone_alphabet, table);
  CheckGrammar(
      RuleInput{script, instances, words, positions, dictionary.dictionary, settings, visemes ? &mouth : nullptr},
      diagnostics);
  result.timeline = Codegen(script, instances, words, settings, &sources.file(file));
  result.timeline.timing = speech.source;
  // The speech channels cost frames x (mouth AUs + visemes) to make: a timeline already past its
  // readers' bounds gets none, so that the command refuses it (E0705) before that work, not after.
  if (visemes && options.speech_channels && TimelineBoundsProblem(result.timeline).empty()) {
    // Counted before they are made: a timeline whose speech channels alone take it past the
    // bounds is refused without Coarticulate's frames x tracks x channels (4 s for 1 MB).
    double channels = SpeechChannelCount(script, speech.phones, table, result.timeline);
    for (const Track& track : result.timeline.tracks)
      channels += static_cast<double>(track.channels.size() + track.speech.size() + track.visemes.size());
    result.bounds_problem = SampleCountProblem(result.timeline.frame_count(), channels);
    if (result.bounds_problem.empty())
      AddSpeechChannels(script, speech.phones, speech.phone_alphabet, table, result.timeline);
  }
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
    diagnostics.EmitForPath(DiagKind::InputTooLarge, path,
                            fmt::format("the script is larger than {} bytes, the limit", limit));
    return {};
  }
  if (error != ReadError::None) {
    diagnostics.EmitForPath(DiagKind::FileNotReadable, path, "cannot read the script: " + ReadErrorText(error, limit));
    return {};
  }
  return CompileText(path, std::move(text), options, sources, diagnostics);
}

}  // namespace mien
