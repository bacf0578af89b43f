// The preview bundle writer (docs/preview-bundle.md). The page does no AU maths: every number
// it draws comes from here, through the runtime's binding of a track to the model's units.
#include "mien/preview/bundle.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <set>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "mien/base/base64.h"
#include "mien/runtime/deform.h"
#include "mien/runtime/head.h"

namespace mien::preview {
namespace {

using json = nlohmann::json;
using runtime::AuUnit;

std::string FloatsBase64(const std::vector<float>& values) { return Base64(values.data(), values.size() * 4); }
std::string UintsBase64(const std::vector<uint32_t>& values) { return Base64(values.data(), values.size() * 4); }

// Base64 grows 3 bytes to 4.
double Encoded(double bytes) { return std::ceil(bytes / 3) * 4; }

json Range(const std::optional<ByteRange>& range) { return json::array({range->first, range->second}); }

}  // namespace

bool DefaultHeadParts(const runtime::Mesh& mesh, std::vector<std::string>& roles, std::vector<uint8_t>& triangle_parts,
                      std::string& error) {
  using runtime::HeadPart;
  std::optional<runtime::Head> head = runtime::LoadBuiltinHead(error);
  if (!head) return false;
  if (head->parts.size() != size_t(mesh.vertices.rows())) {
    error = fmt::format("the built-in head has {} vertex parts for a mesh of {} vertices", head->parts.size(),
                        mesh.vertices.rows());
    return false;
  }
  roles = {"skin", "eye", "teeth", "mouth", "cavity", "lashes", "hidden"};
  enum : uint8_t { kSkin, kEye, kTeeth, kMouth, kCavity, kLashes, kHidden };
  // ICT-FaceKit's vertex ranges (runtime/head/README.upstream.md): the eye-socket part holds the
  // socket (13294..14061), drawn dark, and the lacrimal fluid, eye blend and occlusion shells
  // from 24591 on, helper geometry that is not drawn.
  constexpr int kFirstEyeHelper = 24591;
  auto role_of_vertex = [&](int v) -> uint8_t {
    switch (head->parts[size_t(v)]) {
      case HeadPart::Skin: return kSkin;
      case HeadPart::MouthSocket: return kCavity;
      case HeadPart::EyeSocket: return v >= kFirstEyeHelper ? kHidden : kCavity;
      case HeadPart::UpperTeeth:
      case HeadPart::LowerTeeth: return kTeeth;
      case HeadPart::Tongue: return kMouth;
      case HeadPart::EyeballLeft:
      case HeadPart::EyeballRight: return kEye;
      case HeadPart::Lashes: return kLashes;
    }
    return kSkin;
  };
  triangle_parts.clear();
  for (const auto& face : mesh.faces) {
    uint8_t role = role_of_vertex(face[0]);
    // The lower lash cards lie flat on the lid and, drawn opaque without their alpha texture,
    // read as a black crescent under each eye; the upper ones read as a lash line and stay.
    if (role == kLashes) {
      double y = 0;
      for (int v : face) y += mesh.vertices(v, 1);
      if (y / double(face.size()) < 3.55) role = kHidden;
    }
    for (size_t k = 1; k + 1 < face.size(); ++k) triangle_parts.push_back(role);
  }
  return true;
}

bool MakeBundle(const BundleInput& input, const std::string& output_name, std::string& out, BundleSummary& summary,
                Diagnostics& diagnostics) {
  out.clear();
  // The face speaks as it does in `mien render` and the exports: the speech channels folded into
  // the expression channels by the one rule (docs/visemes.md), so the page's curves are the face's.
  Timeline combined;
  const Timeline& timeline = CombineSpeech(*input.timeline, combined);
  const runtime::Face& face = *input.face;
  const runtime::Mesh& mesh = face.mesh;
  const runtime::AuModel& model = face.model;
  if (std::string problem = TimelineBoundsProblem(timeline); !problem.empty()) {
    diagnostics.EmitForPath(DiagKind::TimelineMalformed, timeline.source, problem);
    return false;
  }
  if (timeline.tracks.empty()) {
    diagnostics.EmitForPath(DiagKind::TimelineMalformed, timeline.source, "the timeline has no track to preview");
    return false;
  }
  const int frames = timeline.frame_count();
  const Eigen::Index vertex_count = mesh.vertices.rows();

  // Morph targets: every unit that some track drives, in the order the tracks' channels first
  // drive them (as the glTF export orders its targets).
  std::vector<const AuUnit*> units;
  for (const AuUnit& unit : model.units_list) units.push_back(&unit);
  std::vector<runtime::UnitDrive> drives;
  std::vector<size_t> morph_units;
  std::vector<int> morph_of_unit(units.size(), -1);
  for (const Track& track : timeline.tracks) {
    drives.emplace_back(model, units, track);
    for (const Channel* channel : drives.back().unbound())
      diagnostics.EmitForPath(DiagKind::AuNotInModel, face.name,
                              fmt::format("the timeline drives {}{} but the model has no unit for it; the preview "
                                          "does not show it",
                                          channel->Name(), track.speaker.empty() ? "" : " of " + track.speaker));
    for (size_t u : drives.back().DrivenInChannelOrder()) {
      if (morph_of_unit[u] >= 0) continue;
      morph_of_unit[u] = int(morph_units.size());
      morph_units.push_back(u);
    }
  }

  // Triangles, by the fan of each polygon (what the glTF export writes).
  std::vector<uint32_t> indices;
  for (const auto& polygon : mesh.faces)
    for (size_t k = 1; k + 1 < polygon.size(); ++k)
      for (int corner : {polygon[0], polygon[k], polygon[k + 1]}) indices.push_back(uint32_t(corner));
  const size_t triangles = indices.size() / 3;
  if (!input.triangle_parts.empty() && input.triangle_parts.size() != triangles) {
    diagnostics.EmitForPath(DiagKind::RuntimeBadOption, face.name,
                            fmt::format("{} triangle parts for {} triangles", input.triangle_parts.size(), triangles));
    return false;
  }

  // The size before anything is encoded: everything but the targets is known now; a target is
  // at most dense (V x 12 bytes).
  size_t channels = 0;
  for (const Track& track : timeline.tracks) channels += track.channels.size();
  const double fixed = Encoded(12.0 * double(vertex_count)) + Encoded(4.0 * double(indices.size())) +
                       Encoded(double(input.triangle_parts.size())) +
                       Encoded(4.0 * double(frames) * double(morph_units.size())) * double(timeline.tracks.size()) +
                       Encoded(4.0 * double(frames)) * double(channels) + Encoded(double(input.wav.size())) +
                       double(input.script_text.size()) * 2 + double(input.diagnostics_json.size()) * 2 +
                       double(input.inspect_json.size());
  const double worst = fixed + Encoded(12.0 * double(vertex_count)) * double(morph_units.size());
  auto too_large = [&](double bytes) {
    diagnostics.EmitForPath(DiagKind::OutputTooLarge, output_name,
                            fmt::format("the preview bundle would be {:.1f} MB ({} frames, {} tracks, {} morph "
                                        "targets, {} vertices), more than the limit of {:.0f} MB (docs/limits.md)",
                                        bytes / 1e6, frames, timeline.tracks.size(), morph_units.size(), vertex_count,
                                        kMaxBundleBytes / 1e6));
    return false;
  };
  if (fixed > kMaxBundleBytes) return too_large(fixed);

  json bundle = {{"format", "mien-preview-bundle"}, {"version", 1}};
  const std::string file = input.has_script ? input.script_file : timeline.source;
  bundle["title"] = input.title.empty() ? file : input.title;
  bundle["fps"] = timeline.fps;
  bundle["duration"] = timeline.duration;
  bundle["frames"] = frames;

  std::vector<float> positions(size_t(vertex_count) * 3);
  for (Eigen::Index i = 0; i < vertex_count; ++i)
    for (int c = 0; c < 3; ++c) positions[size_t(i) * 3 + c] = float(mesh.vertices(i, c));
  json mesh_json = {
      {"vertices", vertex_count}, {"positions", FloatsBase64(positions)}, {"indices", UintsBase64(indices)}};
  if (!input.triangle_parts.empty()) {
    mesh_json["part_roles"] = input.part_roles;
    mesh_json["triangle_parts"] = Base64(input.triangle_parts.data(), input.triangle_parts.size());
  }
  bundle["mesh"] = std::move(mesh_json);

  // Each target sparse when that is smaller: the vertices moving more than kMorphThresholdMm.
  const double threshold = kMorphThresholdMm / (mesh.mm_per_unit > 0 ? mesh.mm_per_unit : 1.0);
  json morphs = json::array();
  double morph_bytes = 0;
  for (size_t u : morph_units) {
    const AuUnit& unit = *units[u];
    runtime::Positions field = runtime::UnitField(unit, mesh.vertices, 1.0);
    if (!field.allFinite()) {
      diagnostics.EmitForPath(DiagKind::ModelMalformed, face.name,
                              fmt::format("the {} unit gives non-finite displacements", runtime::UnitName(unit)));
      return false;
    }
    std::vector<uint32_t> moved;
    for (Eigen::Index i = 0; i < vertex_count; ++i)
      if (field.row(i).norm() > threshold) moved.push_back(uint32_t(i));
    json morph = {{"name", runtime::UnitName(unit)}};
    std::vector<float> deltas;
    if (2 * moved.size() < size_t(vertex_count)) {
      for (uint32_t i : moved)
        for (int c = 0; c < 3; ++c) deltas.push_back(float(field(i, c)));
      morph["indices"] = UintsBase64(moved);
    } else {
      for (Eigen::Index i = 0; i < vertex_count; ++i)
        for (int c = 0; c < 3; ++c) deltas.push_back(float(field(i, c)));
    }
    morph_bytes += Encoded(4.0 * double(deltas.size())) + Encoded(4.0 * double(moved.size()));
    if (fixed + morph_bytes > kMaxBundleBytes) return too_large(std::min(worst, fixed + morph_bytes));
    morph["deltas"] = FloatsBase64(deltas);
    morphs.push_back(std::move(morph));
  }
  bundle["morphs"] = std::move(morphs);

  json tracks = json::array();
  std::vector<double> tau;
  std::vector<double> scratch;
  for (size_t t = 0; t < timeline.tracks.size(); ++t) {
    const Track& track = timeline.tracks[t];
    const TrackSources* sources = t < input.sources.size() ? &input.sources[t] : nullptr;
    std::vector<float> weights;
    weights.reserve(size_t(frames) * morph_units.size());
    for (int f = 0; f < frames; ++f) {
      // The intensities `mien render` deforms by (clamped to [0, 1], 0 for a non-finite value).
      drives[t].Evaluate(timeline, f, tau);
      for (size_t u : morph_units) weights.push_back(float(tau[u]));
    }
    json words = json::array();
    for (size_t w = 0; w < track.words.size(); ++w) {
      const TimedWord& word = track.words[w];
      json item = {{"text", word.text}, {"start", word.start}, {"end", word.end}};
      if (sources && w < sources->words.size() && sources->words[w]) item["source"] = Range(sources->words[w]);
      words.push_back(std::move(item));
    }
    json emblems = json::array();
    for (size_t i = 0; i < track.instances.size(); ++i) {
      const InstanceRecord& record = track.instances[i];
      // The page requires start <= apex <= end; a record rounded past its neighbours is clamped.
      const double start = record.start, end = std::max(record.end, record.start);
      json item = {{"name", record.emblem.empty() ? record.expression : record.emblem},
                   {"start", start},
                   {"apex", std::clamp(record.attack_peak, start, end)},
                   {"relax", std::clamp(record.relax, start, end)},
                   {"end", end}};
      if (sources && i < sources->emblems.size() && sources->emblems[i]) item["source"] = Range(sources->emblems[i]);
      emblems.push_back(std::move(item));
    }
    json channel_list = json::array();
    for (const Channel& channel : track.channels) {
      const std::vector<double>& values = SampledValues(timeline, channel, scratch);
      std::vector<float> samples(values.begin(), values.end());
      std::set<int> driving;
      for (const Curve& curve : channel.curves)
        if (curve.instance >= 0 && size_t(curve.instance) < track.instances.size()) driving.insert(curve.instance);
      channel_list.push_back({{"au", channel.au},
                              {"side", SideSuffix(channel.side)},
                              {"samples", FloatsBase64(samples)},
                              {"instances", std::vector<int>(driving.begin(), driving.end())}});
    }
    json item = {{"weights", FloatsBase64(weights)},
                 {"words", std::move(words)},
                 {"emblems", std::move(emblems)},
                 {"channels", std::move(channel_list)}};
    if (!track.speaker.empty()) item["speaker"] = track.speaker;
    tracks.push_back(std::move(item));
  }
  bundle["tracks"] = std::move(tracks);
  if (input.has_script) bundle["script"] = {{"file", input.script_file}, {"text", input.script_text}};
  if (!input.diagnostics_json.empty()) {
    json parsed = json::parse(input.diagnostics_json, nullptr, /*allow_exceptions=*/false);
    bundle["diagnostics"] = parsed.is_array() ? parsed : json::array();
  }
  if (!input.wav.empty())
    bundle["audio"] = {{"mime", "audio/wav"}, {"data", Base64(input.wav.data(), input.wav.size())}};

  // Invalid UTF-8 in a word or the script is replaced rather than thrown on: the compiler has
  // already refused such a script, and a timeline's strings are checked when read.
  out = bundle.dump(-1, ' ', false, json::error_handler_t::replace);
  // The inspect object is already JSON (tens of MB for a large model): spliced in as the last
  // member rather than parsed again.
  if (!input.inspect_json.empty()) {
    out.pop_back();  // The bundle object's closing '}'.
    out += ",\"inspect\":";
    out += input.inspect_json;
    out += '}';
  }
  summary.frames = frames;
  summary.morphs = int(morph_units.size());
  summary.bytes = out.size();
  return true;
}

}  // namespace mien::preview
