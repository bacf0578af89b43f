// `mien import-greta FILE.xml -o module.mien`: a Greta face library as an editable Mien module.
#include <iostream>

#include <fmt/format.h>

#include "mien/dictionary/loader.h"
#include "mien/greta/greta_import.h"
#include "cli_common.h"
#include "command.h"

namespace mien::cli {
namespace {

class GretaImportCommand : public Command {
 public:
  void Setup(CLI::App& app) override {
    app.add_option("input", input_, "Greta FaceLibrary XML file")->required();
    app.add_option("-o,--output", output_, "Module file to write ('-' for standard output)")->capture_default_str();
    app.add_option("--module", options_.module_name, "The module's @module name")->capture_default_str();
    app.add_option("--prefix", options_.prefix, "Prefix for every entry name (e.g. greta_)");
    app.add_option("--category", options_.category,
                   "Category of every imported entry (default: by Greta class: faceexp emotion, gaze gaze, "
                   "performative conversational)");
    common_.Register(app, /*with_search=*/false);
    app.add_option("--stdlib", common_.stdlib_dir,
                   "Folder holding facs.mien, the AU catalogue (default: the installed stdlib)");
  }

  int Run() override {
    SourceManager sources;
    Diagnostics diagnostics(sources);
    // The catalogue tells which AU numbers FACS defines; without it (no stdlib) only the numbers
    // Greta is known to use outside FACS are reported.
    {
      SourceManager catalogue_sources;
      Diagnostics catalogue_diagnostics(catalogue_sources);
      ModuleSearchPath search;
      search.stdlib_dir = ResolveStdlibDir(common_.stdlib_dir);
      LoadResult catalogue = LoadModules({"stdlib.facs"}, catalogue_sources, catalogue_diagnostics, search);
      if (!catalogue_diagnostics.has_errors())
        for (int au = 1; au <= 99; ++au)
          if (catalogue.dictionary.FindAu(au)) options_.catalogue_aus.insert(au);
    }
    GretaImportResult result = ImportGretaFile(input_, options_, sources, diagnostics);
    PrintDiagnostics(diagnostics, common_);
    // A partial module would silently drop expressions, so nothing is written on errors.
    if (diagnostics.has_errors()) return kExitInputError;
    if (output_ == "-") {
      std::cout << result.module_text;
      return kExitOk;
    }
    std::string error;
    // The module never replaces the XML it was imported from.
    {
      SourceManager check_sources;
      Diagnostics check(check_sources);
      std::vector<std::string> inputs = SourcePaths(sources);
      inputs.push_back(input_);
      if (!CheckOutputs({{"-o", output_}}, inputs, check)) {
        PrintDiagnostics(check, common_);
        return kExitInputError;
      }
    }
    if (!WriteFileAtomically(output_, result.module_text, error)) {
      std::cerr << fmt::format("mien import-greta: error: cannot write '{}': {}\n", output_, error);
      return kExitInputError;
    }
    std::string classes;
    for (const auto& [name, count] : result.classes)
      classes += fmt::format("{}{} {}", classes.empty() ? "" : ", ", count, name);
    std::cerr << fmt::format(
        "mien import-greta: wrote {} expressions ({}; {} AU activations) to {}; "
        "check it with 'mien dict check {}'\n",
        result.expressions, classes, result.actions, output_, output_);
    return kExitOk;
  }

 private:
  std::string input_;
  std::string output_ = "-";
  GretaImportOptions options_;
  CommonOptions common_;
};

}  // namespace

std::unique_ptr<Command> MakeGretaImportCommand() { return std::make_unique<GretaImportCommand>(); }

}  // namespace mien::cli
