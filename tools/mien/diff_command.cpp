// `mien diff A B [--csv OUT]`: per-AU error over time between two timelines or captures
// (timeline JSON, OpenFace CSV, Live Link Face CSV, ARKit weights CSV; detected by content, or
// named by --format-a/-b from interop/include/mien/interop/formats.def).
#include <iostream>

#include <fmt/format.h>

#include "mien/interop/arkit_mapping.h"
#include "mien/interop/diff.h"
#include "mien/interop/formats.h"
#include "mien/interop/import.h"
#include "cli_common.h"
#include "command.h"

namespace mien::cli {

// Defined in export_command.cpp.
std::optional<FileId> ReadInputFile(const std::string& path, SourceManager& sources, Diagnostics& diagnostics);
std::optional<interop::ArkitMapping> LoadMapping(const std::string& path, const std::string& stdlib_dir,
                                                 SourceManager& sources, Diagnostics& diagnostics);

namespace {

class DiffCommand : public Command {
 public:
  void Setup(CLI::App& app) override {
    app.add_option("a", a_, "First timeline (JSON, OpenFace, Live Link Face or ARKit weights CSV)")->required();
    app.add_option("b", b_, "Second timeline (same choices)")->required();
    app.add_option("--csv", csv_, "Also write the table as CSV here");
    app.add_option("--track-a", track_a_, "Track of A: speaker name or 0-based index (default 0)");
    app.add_option("--track-b", track_b_, "Track of B: speaker name or 0-based index (default 0)");
    std::vector<std::string> formats = interop::FormatNames("diff", "in");
    formats.insert(formats.begin(), "auto");
    app.add_option("--format-a", format_a_, "Format of A (default: told by its content)")
        ->check(CLI::IsMember(formats))
        ->capture_default_str();
    app.add_option("--format-b", format_b_, "Format of B (default: told by its content)")
        ->check(CLI::IsMember(formats))
        ->capture_default_str();
    app.add_option("--mapping", mapping_,
                   "AU -> ARKit mapping CSV for Live Link and ARKit inputs (default: STDLIB/arkit_mapping.csv)");
    common_.Register(app, false);
    app.add_option("--stdlib", common_.stdlib_dir, "Folder holding arkit_mapping.csv (default: the installed stdlib)");
  }

  int Run() override {
    SourceManager sources;
    Diagnostics diagnostics(sources);
    int code = Diff(sources, diagnostics);
    PrintDiagnostics(diagnostics, common_);
    return code;
  }

 private:
  int Diff(SourceManager& sources, Diagnostics& diagnostics) {
    std::optional<interop::ArkitMapping> mapping = LoadMapping(mapping_, common_.stdlib_dir, sources, diagnostics);
    if (!mapping) return kExitInputError;
    std::optional<Timeline> a = Load(a_, format_a_, *mapping, sources, diagnostics);
    std::optional<Timeline> b = Load(b_, format_b_, *mapping, sources, diagnostics);
    if (!a || !b) return kExitInputError;
    int ta = Track(*a, track_a_, a_, diagnostics), tb = Track(*b, track_b_, b_, diagnostics);
    if (ta < 0 || tb < 0) return kExitUsage;
    interop::TimelineDiff diff = interop::DiffTimelines(*a, ta, *b, tb);
    std::cout << interop::FormatDiffTable(diff);
    std::string error;
    std::vector<std::string> inputs = SourcePaths(sources);
    inputs.insert(inputs.end(), {a_, b_, mapping_});
    if (!csv_.empty() && !CheckOutputs({{"--csv", csv_}}, inputs, diagnostics)) return kExitInputError;
    if (!csv_.empty() && !WriteFileAtomically(csv_, interop::FormatDiffCsv(diff), error)) {
      diagnostics.EmitForPath(DiagKind::OutputNotWritable, csv_, error);
      return kExitInputError;
    }
    return kExitOk;
  }

  static std::optional<Timeline> Load(const std::string& path, const std::string& format,
                                      const interop::ArkitMapping& mapping, SourceManager& sources,
                                      Diagnostics& diagnostics) {
    std::optional<FileId> file = ReadInputFile(path, sources, diagnostics);
    if (!file) return std::nullopt;
    return interop::ImportAnyTimeline(*file, mapping, diagnostics, format);
  }

  static int Track(const Timeline& timeline, const std::string& spec, const std::string& path,
                   Diagnostics& diagnostics) {
    int track = FindTrack(timeline, spec);
    if (track < 0)
      diagnostics.EmitForPath(
          DiagKind::ExportBadOption, path,
          fmt::format("track '{}' names none of the file's {} tracks", spec, timeline.tracks.size()));
    return track;
  }

  std::string a_, b_, csv_, track_a_, track_b_, mapping_;
  std::string format_a_ = "auto", format_b_ = "auto";
  CommonOptions common_;
};

}  // namespace

std::unique_ptr<Command> MakeDiffCommand() { return std::make_unique<DiffCommand>(); }

}  // namespace mien::cli
