// `mien export TIMELINE.json --format openface|bml|arkit|livelink|gltf|glb -o OUT`: a timeline in
// the formats other tools read (docs/interop.md); with `--rig FILE`, gltf/glb animate the user's own
// glTF rig instead of the built-in face; `mien export --list-formats` prints every format mien
// reads and writes (interop/include/mien/interop/formats.def).
#include <filesystem>
#include <functional>
#include <iostream>

#include <fmt/format.h>

#include "mien/interop/arkit_mapping.h"
#include "mien/interop/bml.h"
#include "mien/interop/formats.h"
#include "mien/interop/smartbody.h"
#include "mien/interop/import.h"
#include "mien/interop/livelink.h"
#include "mien/interop/openface.h"
#include "mien/timeline/timeline_json.h"
#include "cli_common.h"
#include "command.h"
#ifdef MIEN_WITH_RUNTIME
#include "mien/runtime/animate.h"
#include "mien/gltf/gltf_export.h"
#include "mien/gltf/gltf_rig.h"
#endif

namespace mien::cli {

// Shared with diff_command.cpp: reads `path` into `sources` and returns its id, or reports it.
std::optional<FileId> ReadInputFile(const std::string& path, SourceManager& sources, Diagnostics& diagnostics) {
  std::string text, error;
  if (!ReadFile(path, text, &error)) {
    diagnostics.EmitForPath(DiagKind::FileNotReadable, path, error);
    return std::nullopt;
  }
  return sources.Add(path, std::move(text));
}

// The AU -> ARKit mapping from `path`, or from the stdlib folder when `path` is empty.
std::optional<interop::ArkitMapping> LoadMapping(const std::string& path, const std::string& stdlib_dir,
                                                 SourceManager& sources, Diagnostics& diagnostics) {
  std::string file = !path.empty() ? path : ResolveStdlibDir(stdlib_dir) + "/arkit_mapping.csv";
  std::optional<FileId> id = ReadInputFile(file, sources, diagnostics);
  if (!id) return std::nullopt;
  return interop::ParseArkitMapping(*id, diagnostics);
}

namespace {

class ExportCommand : public Command {
 public:
  void Setup(CLI::App& app) override {
    // Printed during parsing, before the required options are checked: `mien export
    // --list-formats` needs no timeline.
    app.add_flag_callback(
        "--list-formats",
        [] {
          std::cout << interop::FormatsMarkdownTable();
          throw CLI::Success();
        },
        "Print every format mien reads and writes (the README's table) and exit");
    app.add_option("timeline", input_, "The timeline (JSON from mien compile)")->required();
    app.add_option("--format", format_, "Output format")
        ->required()
        ->check(CLI::IsMember(interop::FormatNames("export", "out")));
    app.add_option("-o,--output", output_, "Where to write ('-' for standard output)")->required();
    app.add_option("--track", track_, "Track: speaker name or 0-based index (default 0; bml, smartbody: every track)");
    app.add_option("--fps", fps_, "livelink: frame rate of the timecodes")
        ->check(CLI::IsMember({30, 60}))
        ->capture_default_str();
    app.add_option("--mapping", mapping_,
                   "arkit/livelink/--rig: AU -> ARKit mapping CSV (default: STDLIB/arkit_mapping.csv); smartbody: "
                   "viseme names CSV (default: STDLIB/smartbody_visemes.csv)");
    app.add_option("--presence-threshold", threshold_, "openface: AUxx_c is 1 at values >= this")
        ->check(CLI::Range(0.0, 1.0))
        ->capture_default_str();
    app.add_flag("--no-lexemes", no_lexemes_, "bml: always write faceFacs, never faceLexeme");
    app.add_option("--mesh", mesh_, "gltf/glb: mesh (OBJ; default: the built-in face)");
    app.add_option("--model", model_, "gltf/glb: AU model (JSON from mien fit; default: the built-in face's)");
    app.add_option("--rig", rig_,
                   "gltf/glb: your own glTF/GLB avatar, written with one more animation of its ARKit targets");
    app.add_option("--rig-head", rig_head_, "gltf/glb with --rig: the node the head AUs turn (default: head or neck)");
    common_.Register(app, false);
    app.add_option("--stdlib", common_.stdlib_dir, "Folder holding arkit_mapping.csv (default: the installed stdlib)");
    app.add_flag("--strict", strict_, "A channel the format cannot express is an error, not a warning");
  }

  int Run() override {
    SourceManager sources;
    Diagnostics diagnostics(sources);
    if (strict_)
      for (DiagKind kind :
           {DiagKind::ExportChannelDropped, DiagKind::RigChannelsUnmatched, DiagKind::RigTargetsUnmatched})
        diagnostics.policy().SetSeverity(kind, Severity::Error);
    sources_ = &sources;
    int code = Export(sources, diagnostics);
    PrintDiagnostics(diagnostics, common_);
    return diagnostics.has_errors() ? (code == kExitUsage ? kExitUsage : kExitInputError) : kExitOk;
  }

 private:
  int Export(SourceManager& sources, Diagnostics& diagnostics) {
    if ((!rig_.empty() && format_ != "gltf" && format_ != "glb") || (!rig_head_.empty() && rig_.empty())) {
      diagnostics.EmitForPath(DiagKind::ExportBadOption, input_,
                              rig_.empty() ? std::string("--rig-head needs --rig (the glTF file whose joint it names)")
                                           : fmt::format("--rig needs --format gltf or glb, not {}", format_));
      return kExitUsage;
    }
    std::optional<FileId> file = ReadInputFile(input_, sources, diagnostics);
    if (!file) return kExitInputError;
    Timeline timeline;
    std::string error;
    if (!TimelineFromJson(sources.file(*file).text(), timeline, error)) {
      diagnostics.EmitForPath(DiagKind::TimelineMalformed, input_, error);
      return kExitInputError;
    }
    // The face shows speech and expressions combined by the one rule (CombineSpeech, docs/visemes.md);
    // SmartBody's speech file carries the visemes themselves, for the realizer to combine.
    const bool visemes_apart = format_ == "smartbody";
    if (Timeline combined; !visemes_apart && &CombineSpeech(timeline, combined) == &combined)
      timeline = std::move(combined);
    if (timeline.tracks.empty()) {
      diagnostics.EmitForPath(DiagKind::TimelineMalformed, input_, "the timeline has no tracks");
      return kExitInputError;
    }
    int track = FindTrack(timeline, track_);
    if (track < 0) {
      std::string names;
      for (size_t i = 0; i < timeline.tracks.size(); ++i)
        names += fmt::format("{}{} ({})", i ? ", " : "", i, timeline.tracks[i].speaker);
      diagnostics.EmitForPath(DiagKind::ExportBadOption, input_,
                              fmt::format("--track '{}' names no track; the tracks are {}", track_, names));
      return kExitUsage;
    }
    const interop::FormatInfo* format = interop::FindFormat("export", "out", format_);
    if (format && !WithinValueLimit(*format, timeline, sources.file(*file).text().size(), diagnostics))
      return kExitInputError;
    switch (format ? format->id : interop::FormatId::TimelineOut) {
      case interop::FormatId::OpenFaceOut: {
        interop::OpenFaceOptions options;
        options.presence_threshold = threshold_;
        if (!ReportUnmapped(interop::OpenFaceUnmappedChannels(timeline.tracks[size_t(track)]), track, diagnostics))
          return kExitInputError;
        return Write(output_, interop::ExportOpenFaceCsv(timeline, track, options), diagnostics);
      }
      case interop::FormatId::BmlOut: return ExportBml(timeline, track, sources, diagnostics);
      case interop::FormatId::SmartBodyOut: return ExportSmartBody(timeline, track, sources, diagnostics);
      case interop::FormatId::GltfOut:
      case interop::FormatId::GlbOut: return ExportGltf(timeline, track, sources, diagnostics);
      case interop::FormatId::ArkitOut:
      case interop::FormatId::LiveLinkOut: {
        std::optional<interop::ArkitMapping> mapping = LoadMapping(mapping_, common_.stdlib_dir, sources, diagnostics);
        if (!mapping) return kExitInputError;
        // Live Link carries the head and eye turns as angles; the ARKit weights files have no such columns.
        bool livelink = format->id == interop::FormatId::LiveLinkOut;
        if (!ReportUnmapped(interop::ArkitUnmappedChannels(*mapping, timeline.tracks[size_t(track)], livelink), track,
                            diagnostics))
          return kExitInputError;
        if (livelink) return Write(output_, interop::ExportLiveLinkCsv(timeline, track, *mapping, fps_), diagnostics);
        return Write(output_,
                     ArkitJson() ? interop::ExportArkitJson(timeline, track, *mapping)
                                 : interop::ExportArkitCsv(timeline, track, *mapping),
                     diagnostics);
      }
      default: break;
    }
    // CLI11 checked --format against the same rows, so only a row without a case here gets this far.
    diagnostics.EmitForPath(DiagKind::ExportBadOption, input_,
                            fmt::format("--format {} is not exported by this mien", format_));
    return kExitUsage;
  }

  int ExportBml(const Timeline& timeline, int track, SourceManager& sources, Diagnostics& diagnostics) {
    // The timeline keeps words without their punctuation, so the speech text has none here;
    // BmlOptions::spoken_words takes the script's words once the timeline carries them.
    return ExportEachTrack(timeline, track, diagnostics, [&](int i) {
      interop::BmlOptions options;
      options.use_lexemes = !no_lexemes_;
      return interop::ExportBml(timeline, i, options);
    });
  }

  // The utterance file SmartBody's audio-file voice reads beside the WAV that `mien compile` wrote
  // (the timeline's name with .wav), one per track as for BML.
  int ExportSmartBody(const Timeline& timeline, int track, SourceManager& sources, Diagnostics& diagnostics) {
    const std::string file =
        !mapping_.empty() ? mapping_ : ResolveStdlibDir(common_.stdlib_dir) + "/smartbody_visemes.csv";
    std::optional<FileId> id = ReadInputFile(file, sources, diagnostics);
    if (!id) return kExitInputError;
    std::optional<interop::SmartBodyVisemeNames> names = interop::ParseSmartBodyVisemeNames(*id, diagnostics);
    if (!names) return kExitInputError;
    for (size_t i = 0; i < timeline.tracks.size(); ++i) {
      if (!track_.empty() && static_cast<int>(i) != track) continue;
      const Track& t = timeline.tracks[i];
      if (t.visemes.empty())
        diagnostics.EmitForPath(DiagKind::ExportChannelDropped, input_,
                                fmt::format("track {} has no visemes (compiled with --no-visemes?): its file has the "
                                            "word syncs and no <lips>",
                                            i));
      std::vector<std::string> unnamed = interop::UnnamedVisemes(t, *names);
      if (!unnamed.empty()) {
        std::string list;
        for (const std::string& v : unnamed) list += (list.empty() ? "" : ", ") + v;
        diagnostics.EmitForPath(DiagKind::ExportChannelDropped, file,
                                fmt::format("no SmartBody name for {} of track {}'s visemes, which keep Mien's: {}",
                                            unnamed.size(), i, list));
      }
    }
    if (diagnostics.has_errors()) return kExitInputError;
    const std::string audio = std::filesystem::path(input_).replace_extension(".wav").filename().string();
    return ExportEachTrack(timeline, track, diagnostics,
                           [&](int i) { return interop::ExportSmartBodySpeech(timeline, i, *names, audio); });
  }

  // Every track when --track is not given: one document per track, in OUT or, for several tracks,
  // in OUT-STEM.N.EXT files (a BML block is one XML document).
  int ExportEachTrack(const Timeline& timeline, int track, Diagnostics& diagnostics,
                      const std::function<std::string(int)>& block) {
    if (!track_.empty() || timeline.tracks.size() == 1 || output_ == "-") {
      std::string text;
      if (track_.empty() && output_ == "-")
        for (size_t i = 0; i < timeline.tracks.size(); ++i) text += block(static_cast<int>(i));
      else text = block(track);
      return Write(output_, text, diagnostics);
    }
    std::filesystem::path out(output_);
    for (size_t i = 0; i < timeline.tracks.size(); ++i) {
      std::filesystem::path file =
          out.parent_path() / fmt::format("{}.{}{}", out.stem().string(), i, out.extension().string());
      if (Write(file.string(), block(static_cast<int>(i)), diagnostics) != kExitOk) return kExitInputError;
      std::cerr << fmt::format("wrote {} (track {}, {})\n", file.string(), i, timeline.tracks[i].speaker);
    }
    return kExitOk;
  }

  int ExportGltf(const Timeline& timeline, int track, SourceManager& sources, Diagnostics& diagnostics) {
#ifdef MIEN_WITH_RUNTIME
    if (!rig_.empty()) return ExportRig(timeline, track, sources, diagnostics);
    std::optional<runtime::Face> face = runtime::LoadFace(model_, mesh_, sources, diagnostics);
    if (!face) return kExitInputError;
    std::vector<const runtime::AuUnit*> units;
    for (const runtime::AuUnit& unit : face->model.units_list) units.push_back(&unit);
    runtime::UnitDrive drive(face->model, units, timeline.tracks[size_t(track)]);
    std::vector<std::string> unbound;
    for (const Channel* channel : drive.unbound()) unbound.push_back(channel->Name());
    if (!ReportUnmapped(unbound, track, diagnostics)) return kExitInputError;
    runtime::GltfOptions options;
    options.binary = format_ == "glb";
    options.track = track;
    std::string bytes, error;
    if (!runtime::ExportGltf(timeline, face->mesh, face->model, options, bytes, error)) {
      diagnostics.EmitForPath(DiagKind::ExportBadOption, input_, error);
      return kExitInputError;
    }
    return Write(output_, bytes, diagnostics);
#else
    diagnostics.EmitForPath(
        DiagKind::ExportBadOption, input_,
        fmt::format("--format {}: this mien was built without the glTF exporter (runtime/gltf)", format_));
    return kExitUsage;
#endif
  }

#ifdef MIEN_WITH_RUNTIME
  // --rig: the timeline as a new animation of the user's own glTF file (docs/interop.md).
  int ExportRig(const Timeline& timeline, int track, SourceManager& sources, Diagnostics& diagnostics) {
    if (!mesh_.empty() || !model_.empty()) {
      diagnostics.EmitForPath(DiagKind::ExportBadOption, input_,
                              "--rig animates the rig's own morph targets; --mesh and --model belong to the export "
                              "of the built-in face");
      return kExitUsage;
    }
    // Before the work: the output may not replace the rig (or any other input).
    std::vector<std::string> inputs = SourcePaths(*sources_);
    inputs.insert(inputs.end(), {input_, mapping_, rig_});
    if (output_ != "-" && !CheckOutputs({{ "-o", output_ }}, inputs, diagnostics)) return kExitInputError;
    std::optional<interop::ArkitMapping> mapping = LoadMapping(mapping_, common_.stdlib_dir, sources, diagnostics);
    if (!mapping) return kExitInputError;
    runtime::RigOptions options;
    options.binary = format_ == "glb";
    options.track = track;
    options.head_node = rig_head_;
    options.rig_path = rig_;
    options.output_path = output_;
    std::string bytes;
    ReadError read = ReadFileLimited(rig_, bytes, options.limits.max_file_bytes);
    if (read == ReadError::TooLarge) {
      diagnostics.EmitForPath(DiagKind::RigTooLarge, rig_,
                              fmt::format("the file is larger than the limit of {} bytes ({} MiB)",
                                          options.limits.max_file_bytes, options.limits.max_file_bytes >> 20));
      return kExitInputError;
    }
    if (read != ReadError::None) {
      diagnostics.EmitForPath(DiagKind::FileNotReadable, rig_, ReadErrorText(read, options.limits.max_file_bytes));
      return kExitInputError;
    }
    runtime::RigResult result = runtime::AnimateRig(timeline, bytes, *mapping, options);
    for (const runtime::RigMessage& message : result.messages)
      diagnostics.EmitForPath(message.kind, rig_, message.message);
    if (!result.ok || diagnostics.has_errors()) return kExitInputError;
    return Write(output_, result.bytes, diagnostics);
  }
#endif

  // --format arkit writes JSON to a .json output, else CSV.
  bool ArkitJson() const { return std::filesystem::path(output_).extension() == ".json"; }

  // The per-frame formats write a row of values for every frame, whatever the timeline holds: a
  // few hundred bytes of keyed timeline could ask for gigabytes of CSV. Refuses (E0705, before
  // any work) more than ExportValueLimit values for the timeline file's size.
  bool WithinValueLimit(const interop::FormatInfo& format, const Timeline& timeline, size_t timeline_bytes,
                        Diagnostics& diagnostics) {
    double rows = timeline.frame_count(), columns = 0;
    switch (format.id) {
      case interop::FormatId::OpenFaceOut: columns = static_cast<double>(interop::OpenFaceColumns().size()); break;
      case interop::FormatId::ArkitOut:
        columns = ArkitJson() ? interop::kArkitJsonValuesPerFrame : interop::kArkitCsvColumns;
        break;
      case interop::FormatId::LiveLinkOut:
        rows = static_cast<double>(interop::LiveLinkFrameCount(timeline, fps_));
        columns = interop::kLiveLinkColumns;
        break;
      default: return true;  // BML and glTF write keys, not frames.
    }
    const double limit = ExportValueLimit(timeline_bytes);
    if (rows * columns <= limit) return true;
    diagnostics.EmitForPath(
        DiagKind::OutputTooLarge, output_,
        fmt::format("--format {} would write {} rows x {} values, more than the {} values a timeline file of {} bytes "
                    "may be exported to (2^22 + 4 per byte, docs/limits.md)",
                    format_, rows, columns, static_cast<long long>(limit), timeline_bytes));
    return false;
  }

  // Names the channels of track `track` that the format leaves out (ExportChannelDropped, an error
  // with --strict); false when that made it an error, so nothing is written.
  bool ReportUnmapped(const std::vector<std::string>& channels, int track, Diagnostics& diagnostics) {
    if (channels.empty()) return true;
    std::string list;
    for (const std::string& name : channels) list += (list.empty() ? "" : ", ") + name;
    diagnostics.EmitForPath(DiagKind::ExportChannelDropped, input_,
                            fmt::format("--format {} cannot express {} of track {}'s channels, which the export "
                                        "leaves out: {}",
                                        format_, channels.size(), track, list));
    return !diagnostics.has_errors();
  }

  int Write(const std::string& path, const std::string& text, Diagnostics& diagnostics) {
    std::string error;
    if (path == "-") {
      std::cout << text;
      return kExitOk;
    }
    // No output replaces the timeline, the mapping, the mesh or the model it was made from.
    std::vector<std::string> inputs = SourcePaths(*sources_);
    inputs.insert(inputs.end(), {input_, mapping_, mesh_, model_, rig_});
    if (!CheckOutputs({{"-o", path}}, inputs, diagnostics)) return kExitInputError;
    if (!WriteFileAtomically(path, text, error)) {
      diagnostics.EmitForPath(DiagKind::OutputNotWritable, path, error);
      return kExitInputError;
    }
    return kExitOk;
  }

  std::string input_, format_, output_, track_, mapping_, mesh_, model_, rig_, rig_head_;
  const SourceManager* sources_ = nullptr;  // The run's, for the inputs Write must not replace.
  int fps_ = 60;
  double threshold_ = 0.2;
  bool no_lexemes_ = false;
  bool strict_ = false;
  CommonOptions common_;
};

}  // namespace

std::unique_ptr<Command> MakeExportCommand() { return std::make_unique<ExportCommand>(); }

}  // namespace mien::cli
