// `mien preview`: a script (or a timeline) on the face as one self-contained offline HTML page,
// stills and contact sheets of that page in headless Chromium, and a local server that rebuilds it.
#include <cmath>
#include <filesystem>
#include <iostream>
#include <sstream>

#include <fmt/format.h>

#include "mien/base/render.h"
#include "mien/compiler/compile.h"
#include "mien/preview/inspect.h"
#include "mien/runtime/mesh_io.h"
#include "mien/timeline/timeline_json.h"
#ifdef MIEN_HAVE_ESPEAK
#include "mien/timing/speech.h"
#endif
#include "cli_common.h"
#include "command.h"
#include "preview_server.h"
#include "preview_support.h"
#include "truth_options.h"

namespace mien::cli {
namespace {

namespace fs = std::filesystem;

bool EndsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

class PreviewCommand : public Command {
 public:
  void Setup(CLI::App& app) override {
    app.add_option("input", input_, "The script (.mien) or a timeline (.json from mien compile); none with --inspect");
    app.add_option("-o,--output", output_,
                   "The page (.html); with --still or --contact-sheet the PNG; with --stills a folder");
    app.add_option("--title", title_, "The page's heading (default: the script's file name)");
    app.add_option("--bundle", bundle_path_, "Also write the page's bundle JSON here (docs/preview-bundle.md)");
    app.add_option("--fps", fps_, "Frame rate of the page's weights (overrides @fps)")->check(FiniteRange(1.0, 1000.0));
    app.add_option("--timing", timing_, "Word-timing file (overrides @timing)");
    app.add_option("--project", project_, "Project file with @rule and @set lines (default: nearest mien.project)");
    auto* wav = app.add_option("--wav", wav_path_, "A timeline's speech (default: the timeline's name with .wav)");
    app.add_flag("--no-wav", no_wav_, "Leave the speech out of the page")->excludes(wav);
    auto* still = app.add_option("--still", still_, "Render the page at this time (seconds) to the PNG -o");
    auto* stills = app.add_option("--stills", stills_, "Render these times (T1,T2,...) into the folder -o");
    auto* sheet =
        app.add_flag("--contact-sheet", sheet_, "Render one cell per emblem at its apex, labelled, to the PNG -o");
    auto* serve = app.add_flag("--serve", serve_,
                               "Serve the page on 127.0.0.1 and rebuild it when the script, its modules or timing "
                               "files change");
    app.add_option("--port", port_, "Port of --serve")->check(CLI::Range(1, 65535))->capture_default_str();
    auto* video = app.add_option("--video", video_,
                                 "Render the script, with its speech, to this WebM video (VP9 and Opus, through "
                                 "ffmpeg): frame i is the page's still at i / --video-fps");
    app.add_option("--video-fps", video_fps_, "Frame rate of --video")
        ->check(FiniteRange(1.0, 60.0))
        ->capture_default_str();
    app.add_option("--ffmpeg", ffmpeg_, "ffmpeg for --video (default: $MIEN_FFMPEG, ffmpeg on $PATH)");
    auto* inspect = app.add_flag("--inspect", inspect_,
                                 "A page of the face's model instead of a script: per unit the density phi, the "
                                 "direction field Psi and the displacement; with true shapes (--target, --ict-dir) "
                                 "the error map and mien validate's figures");
    inspect->excludes(still, stills, sheet, serve, video);
    video->excludes(still, stills, sheet, serve);
    still->excludes(stills, sheet, serve);
    stills->excludes(sheet, serve);
    sheet->excludes(serve);
    preview_.Register(app);
    truth_.Register(app);
    speech_.Register(app);
    common_.Register(app);
  }

  int Run() override {
    SourceManager sources;
    Diagnostics diagnostics(sources);
    if (serve_) return Serve();
    if (inspect_) return Inspect(sources, diagnostics);
    if (input_.empty()) return Usage(diagnostics, common_, "mien preview", "give the script or timeline to preview");
    if (truth_.given())
      return Usage(diagnostics, common_, "--target", "true shapes are shown by --inspect, which previews no script");
    if (!video_.empty() && !output_.empty())
      return Usage(diagnostics, common_, "--video", "--video names the video; give -o without it for the page");
    if (output_.empty() && video_.empty())
      return Usage(diagnostics, common_, "mien preview",
                   "give -o (the page, the PNG, or the folder of --stills), or --video");
    Built built;
    if (!Build(sources, diagnostics, built)) return Fail(diagnostics, common_);
    const Timeline& timeline = built.timeline;

    std::vector<double> times;
    if (!still_.empty() && !ParseTimes(still_, timeline, times, diagnostics)) return Fail(diagnostics, common_);
    if (!stills_.empty() && !ParseTimes(stills_, timeline, times, diagnostics)) return Fail(diagnostics, common_);
    if (!still_.empty() && times.size() != 1) {
      diagnostics.EmitForPath(DiagKind::PreviewBadTime, "--still", "give one time; --stills takes a list");
      return Fail(diagnostics, common_);
    }

    std::vector<std::string> inputs = built.files_read;
    for (const std::string& extra : {preview_.model, preview_.mesh, built.wav_path})
      if (!extra.empty()) inputs.push_back(extra);
    if (!CheckOutputs({{"-o", stills_.empty() ? output_ : ""}, {"--video", video_}, {"--bundle", bundle_path_}}, inputs,
                      diagnostics))
      return Fail(diagnostics, common_);
    VideoRequest video;
    if (!video_.empty()) {
      // Counted before anything is drawn: every frame costs a SwiftShader render.
      video.fps = video_fps_;
      video.frames = VideoFrameCount(timeline.duration, video_fps_);
      video.ffmpeg = ffmpeg_;
      if (video.frames > kMaxVideoFrames) {
        diagnostics.EmitForPath(
            DiagKind::OutputTooLarge, video_,
            fmt::format("the video would have {} frames ({:.3f} s at {} fps); the limit is {} (docs/limits.md)",
                        video.frames, timeline.duration, video_fps_, kMaxVideoFrames));
        return Fail(diagnostics, common_);
      }
    }

    std::string page, bundle;
    if (!MakePreviewPage(timeline, preview_, built.script, built.diagnostics_json, built.wav, title_,
                         video_.empty() ? output_ : video_, page, bundle_path_.empty() ? nullptr : &bundle, sources,
                         diagnostics))
      return Fail(diagnostics, common_);
    std::string error;
    if (!bundle_path_.empty() && !WriteFileAtomically(bundle_path_, bundle, error)) {
      diagnostics.EmitForPath(DiagKind::OutputNotWritable, bundle_path_, error);
      return Fail(diagnostics, common_);
    }

    if (!video_.empty()) {
      video.wav = built.wav;
      if (!RenderPageVideo(page, video, preview_, video_, diagnostics)) return Fail(diagnostics, common_);
      fmt::print("video: {} ({} frames at {} fps, {:.3f} s{})\n", video_, video.frames, video_fps_,
                 double(video.frames) / video_fps_, video.wav.empty() ? "" : ", with speech");
    } else if (!still_.empty()) {
      if (!RenderPageStill(page, StillHash(times[0], preview_), preview_, output_, diagnostics))
        return Fail(diagnostics, common_);
      fmt::print("still at {:.3f} s: {}\n", times[0], output_);
    } else if (!stills_.empty()) {
      std::error_code ec;
      fs::create_directories(output_, ec);
      if (ec) {
        diagnostics.EmitForPath(DiagKind::OutputNotWritable, output_, fmt::format("cannot create: {}", ec.message()));
        return Fail(diagnostics, common_);
      }
      for (double t : times) {
        std::string path = (fs::path(output_) / fmt::format("still_{:.3f}.png", t)).string();
        if (!RenderPageStill(page, StillHash(t, preview_), preview_, path, diagnostics))
          return Fail(diagnostics, common_);
        fmt::print("still at {:.3f} s: {}\n", t, path);
      }
    } else if (sheet_) {
      std::vector<SheetCell> cells = ApexCells(timeline);
      if (cells.empty()) {
        diagnostics.EmitForPath(DiagKind::PreviewBadTime, input_,
                                "the timeline has no emblem to put on a contact sheet");
        return Fail(diagnostics, common_);
      }
      if (cells.size() > kMaxSheetCells) {
        diagnostics.EmitForPath(DiagKind::OutputTooLarge, output_,
                                fmt::format("{} emblems; a contact sheet holds at most {} cells (docs/limits.md)",
                                            cells.size(), kMaxSheetCells));
        return Fail(diagnostics, common_);
      }
      if (!RenderPageStill(page, SheetHash(cells, preview_), preview_, output_, diagnostics,
                           SheetTimeoutMs(cells.size())))
        return Fail(diagnostics, common_);
      fmt::print("contact sheet of {} emblem{}: {}\n", cells.size(), cells.size() == 1 ? "" : "s", output_);
    } else {
      if (!WriteFileAtomically(output_, page, error)) {
        diagnostics.EmitForPath(DiagKind::OutputNotWritable, output_, error);
        return Fail(diagnostics, common_);
      }
      fmt::print("preview page: {} ({:.1f} MB; {} frames at {} fps, {} track{}{})\n", output_, page.size() / 1e6,
                 timeline.frame_count(), timeline.fps, timeline.tracks.size(), timeline.tracks.size() == 1 ? "" : "s",
                 built.wav.empty() ? "" : ", with speech");
    }
    PrintDiagnostics(diagnostics, common_);
    return kExitOk;
  }

  // At most this many cells on one contact sheet: 256 cells of 320x320 is a 5120x5120 image.
  static constexpr size_t kMaxSheetCells = 256;

 private:
  struct Built {
    Timeline timeline;
    PreviewScript script;
    std::string diagnostics_json, wav, wav_path;
    std::vector<std::string> files_read;
  };

  // The timeline to show: read from a .json file, or compiled from the script. False with
  // diagnostics (a script with errors gives no page, the errors are printed instead, except for
  // --serve with `keep_errors`: there the page lists them while the writer fixes them).
  bool Build(SourceManager& sources, Diagnostics& diagnostics, Built& built, bool keep_errors = false) {
    if (EndsWith(input_, ".json")) {
      std::optional<std::string> text = runtime::ReadFileBytes(input_, diagnostics);
      if (!text) return false;
      std::string error;
      if (!TimelineFromJson(*text, built.timeline, error)) {
        diagnostics.EmitForPath(DiagKind::TimelineMalformed, input_, error);
        return false;
      }
      built.files_read = {input_};
      // The script the timeline was compiled from, when it is still there, fills the text panel
      // (words are matched by their text, so an edited script loses only the changed ones).
      std::string script_text;
      if (!built.timeline.source.empty() && sources.size() == 0 &&
          ReadFileLimited(built.timeline.source, script_text) == ReadError::None) {
        sources.Add(built.timeline.source, std::move(script_text));
        built.script = ScriptSources(sources, built.timeline);
      }
      std::string wav = no_wav_              ? ""
                        : !wav_path_.empty() ? wav_path_
                                             : fs::path(input_).replace_extension(".wav").string();
      std::error_code ec;
      if (!wav.empty() && (!wav_path_.empty() || fs::is_regular_file(wav, ec))) {
        std::optional<std::string> bytes = runtime::ReadFileBytes(wav, diagnostics);
        if (!bytes) return false;
        if (bytes->size() < 44 || bytes->compare(0, 4, "RIFF") != 0 || bytes->compare(8, 4, "WAVE") != 0) {
          diagnostics.EmitForPath(DiagKind::RuntimeBadOption, wav, "not a WAV file (no RIFF/WAVE header)");
          return false;
        }
        built.wav = std::move(*bytes);
        built.wav_path = wav;
      }
      return true;
    }
    CompileOptions options = ScriptCompileOptions(common_, speech_, project_, timing_, fps_);
    CompileResult result = CompileFile(input_, options, sources, diagnostics);
    built.files_read = result.files_read;
    if ((diagnostics.has_errors() && !keep_errors) || !result.produced) return false;
    // Past its readers' bounds with the speech channels, which were therefore not made: refused
    // as `compile` refuses it, rather than shown without a moving mouth.
    if (!result.bounds_problem.empty()) {
      diagnostics.Emit(DiagKind::OutputTooLarge, SourceRange{0, 0, 0},
                       "the compiled timeline is past the limits its readers hold it to: " + result.bounds_problem +
                           " (docs/limits.md)");
      return false;
    }
    built.timeline = std::move(result.timeline);
    built.script = ScriptSources(sources, built.timeline);
    built.diagnostics_json = RenderJson(diagnostics);
#ifdef MIEN_HAVE_ESPEAK
    if (!no_wav_ && !result.speech.empty()) {
      // The speech ends with the last word and the timeline with the last expression, often a
      // second or two later: silence fills the rest, so that the page's audio clock covers the
      // whole take (and a loop or a seek past the last word still plays in sync).
      std::vector<int16_t> samples = result.speech;
      const double wanted = std::ceil(built.timeline.duration * result.speech_sample_rate);
      if (wanted > double(samples.size()) && wanted < 1e9) samples.resize(size_t(wanted), 0);
      built.wav = EncodeWav(samples, result.speech_sample_rate);
    }
#endif
    return true;
  }

  // "0.6" or "0,0.6,1.3": seconds within [0, duration]; E0716 otherwise.
  bool ParseTimes(const std::string& text, const Timeline& timeline, std::vector<double>& times,
                  Diagnostics& diagnostics) const {
    std::stringstream list(text);
    std::string item;
    size_t count = 0;
    while (std::getline(list, item, ',')) {
      if (++count > kMaxSheetCells) {
        diagnostics.EmitForPath(DiagKind::PreviewBadTime, "--stills",
                                fmt::format("more than {} times (docs/limits.md)", kMaxSheetCells));
        return false;
      }
      char* end = nullptr;
      double t = std::strtod(item.c_str(), &end);
      if (item.empty() || end != item.c_str() + item.size() || !std::isfinite(t)) {
        diagnostics.EmitForPath(DiagKind::PreviewBadTime, "mien preview",
                                fmt::format("'{}' is not a time in seconds", EscapeControlBytes(item)));
        return false;
      }
      if (t < 0 || t > timeline.duration + 1e-9) {
        diagnostics.EmitForPath(
            DiagKind::PreviewBadTime, input_,
            fmt::format("{} s is outside the timeline, which lasts {:.3f} s", item, timeline.duration));
        return false;
      }
      times.push_back(t);
    }
    if (times.empty()) {
      diagnostics.EmitForPath(DiagKind::PreviewBadTime, "mien preview", "no time given");
      return false;
    }
    return true;
  }

  // --inspect: the page of the face's model (docs/preview-bundle.md, "inspect"), with the true
  // shapes scored as `mien validate` scores them when given.
  int Inspect(SourceManager& sources, Diagnostics& diagnostics) {
    if (!input_.empty())
      return Usage(diagnostics, common_, "--inspect", "--inspect shows the model of --model/--mesh; give no script");
    if (output_.empty()) return Usage(diagnostics, common_, "mien preview", "give -o (the page)");
    if (truth_.given()) {
      if (int code = truth_.Parse("--inspect", diagnostics, common_); code != kExitOk) return code;
    }
    std::vector<std::string> inputs = truth_.given() ? truth_.InputPaths() : std::vector<std::string>{};
    for (const std::string& extra : {preview_.model, preview_.mesh})
      if (!extra.empty()) inputs.push_back(extra);
    if (!CheckOutputs({{"-o", output_}, {"--bundle", bundle_path_}}, inputs, diagnostics))
      return Fail(diagnostics, common_);
    // No script: a one-second timeline with one silent track carries the face; the page hides
    // its transport in inspect mode.
    Timeline timeline;
    timeline.fps = 30;
    timeline.duration = 1;
    timeline.source = preview_.model.empty() ? "built-in face" : preview_.model;
    timeline.tracks.emplace_back();
    timeline.tracks.back().speaker = "inspect";
    int code = kExitOk;
    size_t unit_count = 0, truth_count = 0;
    Eigen::Index vertex_count = 0;
    auto inspect = [&](const runtime::Face& face, std::string& json) {
      unit_count = face.model.units_list.size();
      vertex_count = face.mesh.vertices.rows();
      preview::InspectInput input;
      input.face = &face;
      if (truth_.given()) {
        std::vector<ScoredUnit> scored;
        code = truth_.Score(face.model, face.name, sources, diagnostics, common_, scored, input.scored_text,
                            input.options);
        if (code != kExitOk) return false;
        for (const ScoredUnit& unit : scored) {
          preview::InspectTruth truth;
          truth.unit = unit.unit;
          truth.vertices = unit.vertices;
          truth.row = unit.row;
          if (!unit.vertices.empty()) truth.errors = runtime::VertexErrors(*unit.unit, unit.points, unit.truth);
          input.truths.push_back(std::move(truth));
        }
        truth_count = input.truths.size();
      }
      return preview::MakeInspect(input, output_, json, diagnostics);
    };
    std::string page, bundle;
    const std::string title = !title_.empty() ? title_ : "inspect: " + timeline.source;
    if (!MakePreviewPage(timeline, preview_, PreviewScript{}, "", "", title, output_, page,
                         bundle_path_.empty() ? nullptr : &bundle, sources, diagnostics, inspect))
      return code != kExitOk ? code : Fail(diagnostics, common_);
    std::string error;
    if (!bundle_path_.empty() && !WriteFileAtomically(bundle_path_, bundle, error)) {
      diagnostics.EmitForPath(DiagKind::OutputNotWritable, bundle_path_, error);
      return Fail(diagnostics, common_);
    }
    if (!WriteFileAtomically(output_, page, error)) {
      diagnostics.EmitForPath(DiagKind::OutputNotWritable, output_, error);
      return Fail(diagnostics, common_);
    }
    fmt::print("inspect page: {} ({:.1f} MB; {} unit{} on {} vertices, {} true shape{})\n", output_, page.size() / 1e6,
               unit_count, unit_count == 1 ? "" : "s", vertex_count, truth_count, truth_count == 1 ? "" : "s");
    PrintDiagnostics(diagnostics, common_);
    return kExitOk;
  }

  CommonOptions common_;
  SpeechOptions speech_;
  PreviewOptions preview_;
  TruthOptions truth_;
  // --serve: the page of the script's folder on 127.0.0.1, rebuilt when a file the compile read
  // changes (the folder's other files are served too, nothing outside it).
  int Serve() {
    auto build = [this](std::string& page, std::vector<std::string>& watched) {
      SourceManager sources;
      Diagnostics diagnostics(sources);
      Built built;
      bool ok = Build(sources, diagnostics, built, /*keep_errors=*/true) &&
                MakePreviewPage(built.timeline, preview_, built.script, built.diagnostics_json, built.wav, title_,
                                "the served page", page, nullptr, sources, diagnostics);
      if (!built.files_read.empty()) watched = built.files_read;
      if (built.files_read.empty()) watched = {input_};
      for (const std::string& extra : {preview_.model, preview_.mesh, built.wav_path})
        if (!extra.empty()) watched.push_back(extra);
      PrintDiagnostics(diagnostics, common_);
      return ok;
    };
    std::string page;
    std::vector<std::string> watched;
    if (!build(page, watched)) return kExitInputError;
    std::string root = fs::path(input_).parent_path().string();
    if (root.empty()) root = ".";
    std::string error;
    ServeCallbacks callbacks{build};
    if (ServePreview(port_, root, page, watched, callbacks, error) != 0) {
      SourceManager sources;
      Diagnostics diagnostics(sources);
      diagnostics.EmitForPath(DiagKind::PreviewServeFailed, fmt::format("127.0.0.1:{}", port_), error);
      return Fail(diagnostics, common_);
    }
    return kExitOk;
  }

  std::string input_, output_, title_, bundle_path_, timing_, project_, wav_path_, still_, stills_, video_, ffmpeg_;
  double fps_ = 0, video_fps_ = 30;
  bool no_wav_ = false, sheet_ = false, serve_ = false, inspect_ = false;
  int port_ = 8737;
};

}  // namespace

std::unique_ptr<Command> MakePreviewCommand() { return std::make_unique<PreviewCommand>(); }

}  // namespace mien::cli
