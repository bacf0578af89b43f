// `mien validate`: the paper's Section 5 figures for a fitted model against the true AU shapes.
#include <fmt/format.h>

#include "mien/runtime/au_targets.h"
#include "mien/runtime/mesh_io.h"
#include "mien/runtime/model_io.h"
#include "mien/runtime/validate.h"
#include "cli_common.h"
#include "command.h"
#include "truth_options.h"

namespace mien::cli {
namespace {

using namespace mien::runtime;

class ValidateCommand : public Command {
 public:
  void Setup(CLI::App& app) override {
    app.add_option("--model", model_path_, "Fitted AU model (JSON from mien fit)")->required();
    truth_.Register(app);
    app.add_option("--csv", csv_, "Write the table as CSV");
    app.add_option("--json", json_, "Write the table and summary as JSON");
    common_.Register(app, /*with_search=*/false);
  }

  int Run() override {
    SourceManager sources;
    Diagnostics diagnostics(sources);
    std::optional<AuModel> model = LoadModel(model_path_, sources, diagnostics);
    if (!model) return Fail(diagnostics, common_);
    if (int code = truth_.Parse("mien validate", diagnostics, common_); code != kExitOk) return code;
    std::vector<std::string> input_paths = truth_.InputPaths();
    input_paths.push_back(model_path_);
    if (!CheckOutputs({{"--csv", csv_}, {"--json", json_}}, input_paths, diagnostics))
      return Fail(diagnostics, common_);
    std::vector<ScoredUnit> scored;
    std::string scored_text;
    ValidationOptions options;
    if (int code = truth_.Score(*model, model_path_, sources, diagnostics, common_, scored, scored_text, options);
        code != kExitOk)
      return code;
    std::vector<ValidationRow> rows;
    for (const ScoredUnit& unit : scored) rows.push_back(unit.row);
    fmt::print("Scored: {}, threshold {} of the max movement; lengths in {}\n", scored_text, options.threshold,
               model->units);
    fmt::print("{}", FormatValidationTable(rows, options.mm_per_unit));
    fmt::print("{}\n", SummaryLine(Summarize(rows), options.mm_per_unit));
    bool ok = true;
    if (!csv_.empty()) ok &= WriteOut(csv_, ValidationCsv(rows, options.mm_per_unit), diagnostics);
    if (!json_.empty()) ok &= WriteOut(json_, ValidationJson(rows, options, scored_text), diagnostics);
    PrintDiagnostics(diagnostics, common_);
    return ok ? kExitOk : kExitInputError;
  }

 private:
  bool WriteOut(const std::string& path, const std::string& text, Diagnostics& diagnostics) {
    std::string error;
    if (WriteFileAtomically(path, text, error)) return true;
    diagnostics.EmitForPath(DiagKind::OutputNotWritable, path, error);
    return false;
  }

  CommonOptions common_;
  TruthOptions truth_;
  std::string model_path_, csv_, json_;
};

}  // namespace

std::unique_ptr<Command> MakeValidateCommand() { return std::make_unique<ValidateCommand>(); }

}  // namespace mien::cli
