// `mien lint FILE...`: every diagnostic for each script; for build systems, a stamp file on a clean
// run and a depfile naming every file the script read.
#include <algorithm>

#include "mien/compiler/compile.h"
#include "cli_common.h"
#include "command.h"

namespace mien::cli {
namespace {

class LintCommand : public Command {
 public:
  void Setup(CLI::App& app) override {
    app.add_option("files", inputs_, "Scripts to check")->required();
    app.add_option("--project", project_, "Project file with @rule and @set lines (default: nearest mien.project)");
    app.add_option("--timing", timing_, "Word-timing file (for a single script)");
    speech_.Register(app);
    app.add_option("-W,--rule", rules_, "Rule severity, NAME=off|note|warning|error (repeatable)");
    app.add_flag("--werror", werror_, "Treat warnings as errors");
    app.add_option("--stamp", stamp_, "Write this (empty) file when the scripts pass, for build systems");
    app.add_option("--depfile", depfile_,
                   "With --stamp: write a Makefile-style depfile for it listing every file read");
    common_.Register(app);
  }

  int Run() override {
    SourceManager sources;
    Diagnostics diagnostics(sources);
    CompileOptions options = ScriptCompileOptions(common_, speech_, project_, timing_);
    options.speech_channels = false;  // Lint writes no timeline; the rules still see the mouth.
    for (const std::string& rule : rules_) {
      size_t eq = rule.find('=');
      std::string name = rule.substr(0, eq), severity = eq == std::string::npos ? "" : rule.substr(eq + 1);
      const DiagKindInfo* info = FindDiagKind(name);
      Severity parsed;
      const bool known_severity = ParseSeverity(severity, parsed);
      if (info && known_severity && parsed != Severity::Error && !IsRelaxable(*info)) {
        diagnostics.EmitForPath(
            DiagKind::BadDirectiveValue, "-W " + rule,
            std::string(info->code) + " (" + info->slug + ") is an input error and cannot be relaxed");
        PrintDiagnostics(diagnostics, common_);
        return kExitUsage;
      }
      if (!info || !known_severity) {
        diagnostics.EmitForPath(DiagKind::UnknownRule, "-W " + rule,
                                "expected -W NAME=off|note|warning|error with a diagnostic code or name");
        PrintDiagnostics(diagnostics, common_);
        return kExitUsage;
      }
      options.rules.emplace_back(name, severity);
    }
    if (!depfile_.empty() && stamp_.empty()) {
      diagnostics.EmitForPath(DiagKind::BadDirectiveValue, "--depfile",
                              "needs --stamp: the depfile names the stamp's inputs");
      PrintDiagnostics(diagnostics, common_);
      return kExitUsage;
    }
    std::vector<std::string> files_read;
    for (const std::string& input : inputs_) {
      // Each script gets its own policy: @rule lines of one file must not leak into the next.
      Diagnostics one(sources);
      CompileResult result = CompileFile(input, options, sources, one);
      files_read.insert(files_read.end(), result.files_read.begin(), result.files_read.end());
      for (const Diagnostic& d : one.all()) Append(diagnostics, d);
    }
    const bool failed = diagnostics.has_errors() || (werror_ && diagnostics.warning_count() > 0);
    if (!failed && !stamp_.empty()) {
      // Depfile first: a stamp without its depfile would let the build skip a needed rerun.
      std::sort(files_read.begin(), files_read.end());
      files_read.erase(std::unique(files_read.begin(), files_read.end()), files_read.end());
      std::string error;
      if (!CheckOutputs({{"--stamp", stamp_}, {"--depfile", depfile_}}, files_read, diagnostics)) {
        // Refused: E0704 names the clash.
      } else if (!depfile_.empty() && !WriteDepfile(depfile_, stamp_, files_read, diagnostics)) {
        // WriteDepfile reported why.
      } else if (!WriteFileAtomically(stamp_, "", error))
        diagnostics.EmitForPath(DiagKind::OutputNotWritable, stamp_, error);
    }
    PrintDiagnostics(diagnostics, common_);
    if (failed || diagnostics.has_errors()) return kExitInputError;
    return kExitOk;
  }

 private:
  static void Append(Diagnostics& into, const Diagnostic& d) {
    Diagnostic& copy = into.Emit(d.kind, d.range, d.message);
    copy.severity = d.severity;
    copy.notes = d.notes;
    copy.fix = d.fix;
    copy.path = d.path;
  }

  std::vector<std::string> inputs_, rules_;
  std::string project_, timing_, stamp_, depfile_;
  bool werror_ = false;
  CommonOptions common_;
  SpeechOptions speech_;
};

}  // namespace

std::unique_ptr<Command> MakeLintCommand() { return std::make_unique<LintCommand>(); }

}  // namespace mien::cli
