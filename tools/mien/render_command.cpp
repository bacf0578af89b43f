// `mien render`: timeline + AU model + mesh -> deformed meshes (OBJ sequence, PC2 point cache).
#include <algorithm>
#include <chrono>
#include <filesystem>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "mien/timeline/timeline_json.h"
#include "mien/runtime/align.h"
#include "mien/runtime/animate.h"
#include "mien/runtime/deform.h"
#include "mien/runtime/mesh_io.h"
#include "mien/runtime/pc2.h"
#include "cli_common.h"
#include "command.h"

namespace mien::cli {
namespace {

using namespace mien::runtime;

class RenderCommand : public Command {
 public:
  void Setup(CLI::App& app) override {
    app.add_option("timeline", timeline_path_, "Timeline JSON (mien compile --format json)")->required();
    app.add_option("--model", model_path_, "AU model (JSON from mien fit); default: the built-in face's");
    app.add_option("--mesh", mesh_path_, "Mesh to deform (OBJ); default: the built-in face");
    app.add_option("--obj-dir", obj_dir_, "Write one OBJ per frame here (frame_00000.obj, ...)");
    app.add_option("--pc2", pc2_path_, "Write the whole animation as a PC2 point cache");
    app.add_option("--track", track_, "Speaker whose track to render (default: the first)");
    app.add_option("--align", align_path_,
                   "Landmarks JSON {\"mesh\":{NAME:vertex},\"model\":{NAME:[x,y,z]}} for a mesh in another frame");
    auto* wav =
        app.add_option("--wav", wav_path_,
                       "Speech to copy beside the animation (default: the timeline's name with .wav, if it exists)");
    app.add_flag("--no-wav", no_wav_, "Do not copy the speech")->excludes(wav);
    common_.Register(app, /*with_search=*/false);
  }

  int Run() override {
    SourceManager sources;
    Diagnostics diagnostics(sources);
    if (obj_dir_.empty() && pc2_path_.empty())
      return Usage(diagnostics, common_, "mien render", "give --obj-dir DIR and/or --pc2 FILE");

    std::optional<std::string> text = ReadFileBytes(timeline_path_, diagnostics);
    if (!text) return Fail(diagnostics, common_);
    Timeline timeline;
    std::string error;
    if (!TimelineFromJson(*text, timeline, error)) {
      diagnostics.EmitForPath(DiagKind::TimelineMalformed, timeline_path_, error);
      return Fail(diagnostics, common_);
    }
    if (!(timeline.fps > 0) || !std::isfinite(timeline.duration) || timeline.duration < 0 ||
        timeline.duration * timeline.fps > 1e7) {
      diagnostics.EmitForPath(
          DiagKind::TimelineMalformed, timeline_path_,
          fmt::format("fps {} and duration {} s give no usable frame count", timeline.fps, timeline.duration));
      return Fail(diagnostics, common_);
    }
    // The face shows speech and expressions combined by the one rule (CombineSpeech, docs/visemes.md).
    if (Timeline combined; &CombineSpeech(timeline, combined) == &combined) timeline = std::move(combined);
    const int track_index = FindTrack(timeline, track_);
    const Track* track = track_index < 0 ? nullptr : &timeline.tracks[static_cast<size_t>(track_index)];
    if (!track) {
      diagnostics.EmitForPath(
          DiagKind::TimelineMalformed, timeline_path_,
          track_.empty() ? "the timeline has no track" : fmt::format("no track for speaker '{}'", track_));
      return Fail(diagnostics, common_);
    }

    std::optional<Face> face = LoadFace(model_path_, mesh_path_, sources, diagnostics);
    if (!face) return Fail(diagnostics, common_);
    const Mesh& mesh = face->mesh;
    const AuModel& model = face->model;

    // A mesh in another frame is deformed in the model's frame and mapped back.
    Positions frame_vertices = mesh.vertices;
    Similarity to_model, back;
    bool aligned = false;
    if (!align_path_.empty()) {
      if (!Align(mesh, sources, diagnostics, to_model)) return Fail(diagnostics, common_);
      frame_vertices = Transform(to_model, mesh.vertices);
      back = to_model.Inverse();
      aligned = true;
    }

    Deformer deformer(model, frame_vertices);
    const std::vector<const AuUnit*>& units = deformer.units();
    UnitDrive drive(model, units, *track);
    for (const Channel* channel : drive.unbound())
      diagnostics.EmitForPath(DiagKind::AuNotInModel, face->name,
                              fmt::format("the timeline drives {} but the model has no unit for it", channel->Name()));

    const int frames = timeline.frame_count();
    const int n = static_cast<int>(mesh.vertices.rows());
    if (!CheckOutputFiles(diagnostics)) return Fail(diagnostics, common_);
    if (!CheckOutputSize(frames, n, text->size(), diagnostics)) return Fail(diagnostics, common_);
    Pc2Writer pc2;
    if (!pc2_path_.empty() && !pc2.Open(pc2_path_, n, frames, 0.0f, 1.0f, diagnostics))
      return Fail(diagnostics, common_);
    if (!obj_dir_.empty()) {
      std::error_code ec;
      std::filesystem::create_directories(obj_dir_, ec);
      if (ec) {
        diagnostics.EmitForPath(DiagKind::OutputNotWritable, obj_dir_, fmt::format("cannot create: {}", ec.message()));
        return Fail(diagnostics, common_);
      }
      if (!ClearObjDir(diagnostics)) return Fail(diagnostics, common_);
    }
    std::vector<float> xyz(3 * static_cast<size_t>(n));
    std::vector<double> tau(units.size());
    Positions out(n, 3);
    int max_active = 0;
    double deform_seconds = 0;
    for (int f = 0; f < frames; ++f) {
      drive.Evaluate(timeline, f, tau);
      const int active = static_cast<int>(std::count_if(tau.begin(), tau.end(), [](double v) { return v > 0; }));
      max_active = std::max(max_active, active);
      auto start = std::chrono::steady_clock::now();
      deformer.Apply(tau, xyz.data());
      if (aligned) {
        for (int i = 0; i < n; ++i) {
          Eigen::Vector3d p = back.Apply(Eigen::Vector3d(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]));
          for (int k = 0; k < 3; ++k) xyz[3 * static_cast<size_t>(i) + k] = static_cast<float>(p(k));
        }
      }
      deform_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      // A failed write (a full disk, the file size limit) ends the run: the frames after it
      // would only fill the disk further. Commit reports the error and removes the temporary.
      if (!pc2_path_.empty() && !pc2.WriteFrame(xyz.data())) break;
      if (!obj_dir_.empty()) {
        for (int i = 0; i < n; ++i)
          for (int k = 0; k < 3; ++k) out(i, k) = xyz[3 * static_cast<size_t>(i) + k];
        std::string path = (std::filesystem::path(obj_dir_) / fmt::format("frame_{:05d}.obj", f)).string();
        if (!WriteObj(path, mesh, out, diagnostics)) return FailClearingObjDir(diagnostics);
      }
    }
    if (!pc2_path_.empty() && !pc2.Commit(diagnostics)) return FailClearingObjDir(diagnostics);
    std::string speech_out;
    if (!CopySpeech(diagnostics, speech_out)) return FailClearingObjDir(diagnostics);
    fmt::print("rendered {} frames at {} fps, {} vertices, {} of {} units driven (at most {} at once)\n", frames,
               timeline.fps, n, drive.driven_count(), units.size(), max_active);
    fmt::print("deformation: {:.2f} ms per frame{}\n", frames ? 1e3 * deform_seconds / frames : 0.0,
               aligned ? " (including the alignment back to the mesh frame)" : "");
    if (!obj_dir_.empty()) fmt::print("OBJ sequence: {}/frame_00000.obj ...\n", obj_dir_);
    if (!pc2_path_.empty()) fmt::print("point cache: {}\n", pc2_path_);
    if (!speech_out.empty()) fmt::print("speech: {}\n", speech_out);
    PrintDiagnostics(diagnostics, common_);
    return kExitOk;
  }

 private:
  // The WAV `mien compile` wrote beside the timeline goes with the animation: --wav, else the
  // timeline's name with .wav if that exists; "" for none.
  std::string SpeechSource() const {
    namespace fs = std::filesystem;
    if (no_wav_) return "";
    if (!wav_path_.empty()) return wav_path_;
    std::error_code ec;
    std::string source = fs::path(timeline_path_).replace_extension(".wav").string();
    return fs::is_regular_file(source, ec) ? source : "";  // Timed without espeak-ng: no speech.
  }
  // Where the speech goes: into the OBJ folder as speech.wav, else beside the point cache.
  std::string SpeechTarget() const {
    namespace fs = std::filesystem;
    return !obj_dir_.empty() ? (fs::path(obj_dir_) / "speech.wav").string()
                             : fs::path(pc2_path_).replace_extension(".wav").string();
  }

  // The files of one run in --obj-dir: frame_NNNNN.obj and speech.wav.
  static bool IsRunFile(const std::string& name) {
    if (name == "speech.wav") return true;
    if (name.size() < 11 || name.compare(0, 6, "frame_") != 0 || name.compare(name.size() - 4, 4, ".obj") != 0)
      return false;
    return std::all_of(name.begin() + 6, name.end() - 4, [](char c) { return c >= '0' && c <= '9'; });
  }

  // No output may replace an input: --pc2 and the speech copy are compared with every input,
  // and an input in --obj-dir named like a file of a run (which ClearObjDir removes) is refused.
  bool CheckOutputFiles(Diagnostics& diagnostics) const {
    namespace fs = std::filesystem;
    const std::string speech = SpeechSource();
    std::vector<std::string> inputs = {timeline_path_, model_path_, mesh_path_, align_path_, speech};
    std::vector<OutputArg> outputs = {{"--pc2", pc2_path_}};
    // A speech file already where it would be copied (out.json's out.wav beside out.pc2) stays
    // where it is; CopySpeech does not copy it onto itself.
    if (!speech.empty() && !SameFile(speech, SpeechTarget())) outputs.push_back({"the speech copy", SpeechTarget()});
    bool ok = CheckOutputs(outputs, inputs, diagnostics);
    if (obj_dir_.empty()) return ok;
    for (const std::string& input : inputs) {
      if (input.empty() || !IsRunFile(fs::path(input).filename().string())) continue;
      std::string folder = fs::path(input).parent_path().empty() ? "." : fs::path(input).parent_path().string();
      if (!SameFile(folder, obj_dir_)) continue;
      diagnostics.EmitForPath(DiagKind::OutputClobbersInput, input,
                              fmt::format("the input {} is in --obj-dir {}, whose frame_*.obj and speech.wav this "
                                          "run replaces",
                                          input, obj_dir_));
      ok = false;
    }
    return ok;
  }

  // Frames x vertices is what the point cache and the OBJ sequence hold: bounded before any frame
  // is deformed, in proportion to the timeline file (RenderPointLimit; a 608-byte timeline once
  // asked for 10 M frames of a 16,002-vertex head, 1.9 TB of PC2), and a point cache must fit in
  // its folder's free space.
  bool CheckOutputSize(int frames, int vertices, size_t timeline_bytes, Diagnostics& diagnostics) const {
    const double points = static_cast<double>(frames) * static_cast<double>(vertices);
    const double limit = RenderPointLimit(timeline_bytes);
    if (points > limit) {
      diagnostics.EmitForPath(DiagKind::OutputTooLarge, timeline_path_,
                              fmt::format("{} frames x {} vertices is {:.0f} points, more than the {:.0f} a timeline "
                                          "file of {} bytes may be rendered to (2^26 + 2048 per byte, at most 2^30; "
                                          "docs/limits.md)",
                                          frames, vertices, points, limit, timeline_bytes));
      return false;
    }
    if (pc2_path_.empty() || IsWrittenThrough(pc2_path_)) return true;
    namespace fs = std::filesystem;
    std::error_code ec;
    fs::path folder = fs::path(pc2_path_).parent_path().empty() ? fs::path(".") : fs::path(pc2_path_).parent_path();
    fs::space_info space = fs::space(folder, ec);
    const double bytes = 32 + 12 * points;
    if (!ec && bytes > static_cast<double>(space.available)) {
      diagnostics.EmitForPath(DiagKind::OutputTooLarge, pc2_path_,
                              fmt::format("the point cache needs {:.1f} MB; {} has {:.1f} MB free", bytes / 1e6,
                                          folder.string(), static_cast<double>(space.available) / 1e6));
      return false;
    }
    return true;
  }

  // --obj-dir holds exactly one run's frames: the frame_*.obj and speech.wav of an earlier run
  // are removed before the first frame is written (a shorter run would otherwise leave the old
  // tail behind), and this run's when it fails. Other files in the folder are left alone.
  bool ClearObjDir(Diagnostics& diagnostics) const {
    namespace fs = std::filesystem;
    std::error_code ec;
    std::vector<fs::path> stale;
    for (fs::directory_iterator it(obj_dir_, ec), end; !ec && it != end; it.increment(ec)) {
      std::error_code type_ec;
      if (IsRunFile(it->path().filename().string()) && !it->is_directory(type_ec)) stale.push_back(it->path());
    }
    for (const fs::path& path : stale) {
      if (!ec) fs::remove(path, ec);
    }
    if (!ec) return true;
    diagnostics.EmitForPath(DiagKind::OutputNotWritable, obj_dir_,
                            fmt::format("cannot remove the frames of an earlier run: {}", ec.message()));
    return false;
  }
  int FailClearingObjDir(Diagnostics& diagnostics) {
    if (!obj_dir_.empty()) ClearObjDir(diagnostics);
    return Fail(diagnostics, common_);
  }

  // Copies the speech (SpeechSource) to SpeechTarget; `written` is empty when there is none.
  bool CopySpeech(Diagnostics& diagnostics, std::string& written) {
    std::string source = SpeechSource();
    if (source.empty()) return true;
    if (SameFile(source, SpeechTarget())) {
      written = source;  // Already beside the point cache.
      return true;
    }
    std::optional<std::string> bytes = ReadFileBytes(source, diagnostics);
    if (!bytes) return false;
    if (bytes->size() < 44 || bytes->compare(0, 4, "RIFF") != 0 || bytes->compare(8, 4, "WAVE") != 0) {
      diagnostics.EmitForPath(DiagKind::RuntimeBadOption, source, "not a WAV file (no RIFF/WAVE header)");
      return false;
    }
    std::string target = SpeechTarget();
    std::string error;
    if (!WriteFileAtomically(target, *bytes, error)) {
      diagnostics.EmitForPath(DiagKind::OutputNotWritable, target, error);
      return false;
    }
    written = target;
    return true;
  }

  bool Align(const Mesh& mesh, SourceManager& sources, Diagnostics& diagnostics, Similarity& similarity) {
    std::optional<std::string> text = ReadFileBytes(align_path_, diagnostics);
    if (!text) return false;
    nlohmann::json doc;
    try {
      doc = nlohmann::json::parse(*text);
    } catch (const nlohmann::json::exception& e) {
      diagnostics.EmitForPath(DiagKind::AlignmentFailed, align_path_, fmt::format("invalid JSON: {}", e.what()));
      return false;
    }
    if (!doc.is_object() || !doc.contains("mesh") || !doc["mesh"].is_object() || !doc.contains("model") ||
        !doc["model"].is_object()) {
      diagnostics.EmitForPath(DiagKind::AlignmentFailed, align_path_, "expected objects \"mesh\" and \"model\"");
      return false;
    }
    std::vector<Eigen::Vector3d> from, to;
    for (auto& [name, value] : doc["mesh"].items()) {
      if (!doc["model"].contains(name)) continue;
      const auto& target = doc["model"][name];
      Eigen::Vector3d p;
      if (value.is_number_integer()) {
        long long index = value.get<long long>();
        if (index < 0 || index >= mesh.vertices.rows()) {
          diagnostics.EmitForPath(
              DiagKind::MeshIndexOutOfRange, align_path_,
              fmt::format("mesh.{}: vertex {} is out of range ({} vertices)", name, index, mesh.vertices.rows()));
          return false;
        }
        p = mesh.vertices.row(index).transpose();
      } else if (value.is_string() && mesh.landmarks.count(value.get<std::string>())) {
        p = mesh.vertices.row(mesh.landmarks.at(value.get<std::string>())).transpose();
      } else {
        diagnostics.EmitForPath(DiagKind::AlignmentFailed, align_path_,
                                fmt::format("mesh.{}: expected a vertex index or a landmark name of the mesh", name));
        return false;
      }
      if (!target.is_array() || target.size() != 3 || !target[0].is_number() || !target[1].is_number() ||
          !target[2].is_number()) {
        diagnostics.EmitForPath(DiagKind::AlignmentFailed, align_path_,
                                fmt::format("model.{}: expected [x, y, z]", name));
        return false;
      }
      from.push_back(p);
      to.emplace_back(target[0].get<double>(), target[1].get<double>(), target[2].get<double>());
    }
    Positions a(static_cast<Eigen::Index>(from.size()), 3), b(static_cast<Eigen::Index>(to.size()), 3);
    for (size_t i = 0; i < from.size(); ++i) {
      a.row(static_cast<Eigen::Index>(i)) = from[i].transpose();
      b.row(static_cast<Eigen::Index>(i)) = to[i].transpose();
    }
    if (!AlignSimilarity(a, b, similarity)) {
      diagnostics.EmitForPath(DiagKind::AlignmentFailed, align_path_,
                              fmt::format("{} shared landmarks: need at least 3, not collinear", from.size()));
      return false;
    }
    return true;
  }

  CommonOptions common_;
  std::string timeline_path_, model_path_, mesh_path_, obj_dir_, pc2_path_, track_, align_path_, wav_path_;
  bool no_wav_ = false;
};

}  // namespace

std::unique_ptr<Command> MakeRenderCommand() { return std::make_unique<RenderCommand>(); }

}  // namespace mien::cli
