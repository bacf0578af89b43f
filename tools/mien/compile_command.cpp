// `mien compile FILE -o OUT`: a script to an AU timeline.
#include <filesystem>
#include <iostream>

#include <fmt/format.h>

#include "mien/compiler/compile.h"
#include "mien/timeline/timeline_json.h"
#ifdef MIEN_HAVE_ESPEAK
#include "mien/timing/speech.h"
#endif
#include "cli_common.h"
#include "command.h"

namespace mien::cli {
namespace {

class CompileCommand : public Command {
 public:
  void Setup(CLI::App& app) override {
    app.add_option("file", input_, "The script to compile (.mien)")->required();
    app.add_option("-o,--output", output_, "Where to write the timeline ('-' for standard output)")->required();
    app.add_option("--format", format_, "Output format")->check(CLI::IsMember({"json", "csv"}))->capture_default_str();
    app.add_option("--fps", fps_, "Frame rate of the samples (overrides @fps)")->check(FiniteRange(1.0, 1000.0));
    app.add_option("--timing", timing_, "Word-timing file (TextGrid, JSON word list, WebVTT, SRT; overrides @timing)");
    app.add_option("--project", project_, "Project file with @rule and @set lines (default: nearest mien.project)");
    app.add_option("--depfile", depfile_, "Write a Makefile-style depfile listing every file read");
    app.add_flag("--no-samples", no_samples_, "JSON: keep only the curves, not the per-frame samples");
    speech_.Register(app);
    auto* wav = app.add_option("--wav", wav_, "Where to write espeak-ng's speech (default: the output with .wav)");
    app.add_flag("--no-wav", no_wav_, "Do not write the speech")->excludes(wav);
    common_.Register(app);
  }

  int Run() override {
    SourceManager sources;
    Diagnostics diagnostics(sources);
    CompileOptions options = ScriptCompileOptions(common_, speech_, project_, timing_, fps_);
    CompileResult result = CompileFile(input_, options, sources, diagnostics);
    // The compiler writes only what its readers read back (export and render refuse a timeline
    // of over a day): checked before the samples are made, which is the costly part.
    if (!diagnostics.has_errors() && result.produced) {
      std::string problem =
          !result.bounds_problem.empty() ? result.bounds_problem : TimelineBoundsProblem(result.timeline);
      if (!problem.empty()) {
        SourceRange script = sources.size() > 0 ? SourceRange{0, 0, 0} : SourceRange{};
        diagnostics.Emit(
            DiagKind::OutputTooLarge, script,
            "the compiled timeline is past the limits its readers hold it to: " + problem + " (docs/limits.md)");
        return Fail(diagnostics, common_);
      }
    }
    if (!diagnostics.has_errors() && result.produced) {
      std::string text =
          format_ == "csv" ? TimelineToCsv(result.timeline) : TimelineToJson(result.timeline, !no_samples_);
      std::string error;
      // No output may replace a file the run read or another of its outputs, and a depfile
      // that Make or Ninja would misread is refused: both before anything is written.
      if (!CheckOutputs({{"-o", output_}, {"--wav", result.speech.empty() ? "" : WavPath()}, {"--depfile", depfile_}},
                        result.files_read, diagnostics))
        return Fail(diagnostics, common_);
      std::optional<std::string> deps;
      if (!depfile_.empty() && !(deps = DepfileText(output_, result.files_read, error))) {
        diagnostics.EmitForPath(DiagKind::OutputNotWritable, depfile_, error);
        return Fail(diagnostics, common_);
      }
#ifdef MIEN_HAVE_ESPEAK
      // The speech is staged first and moved into place only once the timeline is written, so
      // a failure of either leaves neither new file behind.
      StagedWav staged;
      std::string wav_path = WavPath();
      bool wav = !wav_path.empty() && !result.speech.empty();
      if (wav && !staged.Stage(wav_path, result.speech, result.speech_sample_rate, error)) {
        diagnostics.EmitForPath(DiagKind::OutputNotWritable, wav_path, error);
      } else
#endif
          if (output_ == "-") {
        std::cout << text;
      } else if (!WriteFileAtomically(output_, text, error)) {
        diagnostics.EmitForPath(DiagKind::OutputNotWritable, output_, error);
      }
#ifdef MIEN_HAVE_ESPEAK
      if (wav && !diagnostics.has_errors() && !staged.Commit(error))
        diagnostics.EmitForPath(DiagKind::OutputNotWritable, wav_path, error);
#endif
      if (!depfile_.empty() && !diagnostics.has_errors()) {
        if (!WriteFileAtomically(depfile_, *deps, error))
          diagnostics.EmitForPath(DiagKind::OutputNotWritable, depfile_, error);
      }
    }
    PrintDiagnostics(diagnostics, common_);
    return diagnostics.has_errors() ? kExitInputError : kExitOk;
  }

 private:
  // --wav, else the output's name with .wav (none for standard output or --no-wav).
  std::string WavPath() const {
    if (no_wav_) return "";
    if (!wav_.empty()) return wav_;
    if (output_ == "-") return "";
    std::string path = std::filesystem::path(output_).replace_extension(".wav").string();
    return path == output_ ? path + ".wav" : path;
  }

  std::string input_, output_, format_ = "json", timing_, project_, depfile_;
  std::string wav_;
  double fps_ = 0;
  bool no_samples_ = false, no_wav_ = false;
  CommonOptions common_;
  SpeechOptions speech_;
};

}  // namespace

std::unique_ptr<Command> MakeCompileCommand() { return std::make_unique<CompileCommand>(); }

}  // namespace mien::cli
