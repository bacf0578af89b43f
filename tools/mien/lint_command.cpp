// `mien lint FILE...`: every diagnostic for each script, no output files.
#include "compiler/driver/compile.h"
#include "tools/mien/cli_common.h"
#include "tools/mien/command.h"

namespace mien::cli {
namespace {

class LintCommand : public Command {
 public:
  void Setup(CLI::App& app) override {
    app.add_option("files", inputs_, "Scripts to check")->required();
    app.add_option("--project", project_, "Project file with @rule and @set lines (default: nearest mien.project)");
    app.add_option("--timing", timing_, "Word-timing file (for a single script)");
    app.add_option("--speech", speech_, "Word timing without a timing file: auto (espeak-ng when built in), text, espeak")
        ->check(CLI::IsMember({"auto", "text", "espeak"}))
        ->capture_default_str();
    app.add_option("--voice", voice_, "espeak-ng voice (overrides @set speech.voice; default en-us)");
    app.add_option("--wpm", wpm_, "espeak-ng words per minute (overrides @set speech.wpm; default 175)")
        ->check(CLI::Range(80, 450));
    app.add_option("-W,--rule", rules_, "Rule severity, NAME=off|note|warning|error (repeatable)");
    app.add_flag("--werror", werror_, "Treat warnings as errors");
    common_.Register(app);
  }

  int Run() override {
    SourceManager sources;
    Diagnostics diagnostics(sources);
    CompileOptions options;
    options.search = common_.Search();
    options.project_file = project_;
    options.timing_file = timing_;
    ParseSpeechSource(speech_, options.speech);
    options.voice = voice_;
    options.words_per_minute = wpm_;
    for (const std::string& rule : rules_) {
      size_t eq = rule.find('=');
      std::string name = rule.substr(0, eq), severity = eq == std::string::npos ? "" : rule.substr(eq + 1);
      const DiagKindInfo* info = FindDiagKind(name);
      if (info && severity != "error" && !IsRelaxable(*info)) {
        diagnostics.EmitForPath(DiagKind::BadDirectiveValue, "-W " + rule,
                                std::string(info->code) + " (" + info->slug + ") is an input error and cannot be relaxed");
        PrintDiagnostics(diagnostics, common_);
        return kExitUsage;
      }
      if (!info || (severity != "off" && severity != "note" && severity != "warning" && severity != "error")) {
        diagnostics.EmitForPath(DiagKind::UnknownRule, "-W " + rule,
                                "expected -W NAME=off|note|warning|error with a diagnostic code or name");
        PrintDiagnostics(diagnostics, common_);
        return kExitUsage;
      }
      options.rules.emplace_back(name, severity);
    }
    for (const std::string& input : inputs_) {
      // Each script gets its own policy: @rule lines of one file must not leak into the next.
      Diagnostics one(sources);
      CompileFile(input, options, sources, one);
      for (const Diagnostic& d : one.all()) Append(diagnostics, d);
    }
    PrintDiagnostics(diagnostics, common_);
    if (diagnostics.has_errors() || (werror_ && diagnostics.warning_count() > 0)) return kExitInputError;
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
  std::string project_, timing_;
  bool werror_ = false;
  std::string speech_ = "auto", voice_;
  int wpm_ = 0;
  CommonOptions common_;
};

}  // namespace

std::unique_ptr<Command> MakeLintCommand() { return std::make_unique<LintCommand>(); }

}  // namespace mien::cli
