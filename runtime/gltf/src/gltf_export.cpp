// glTF 2.0 export over tinygltf: one buffer, one mesh with a morph target per driven AU unit, one
// LINEAR "weights" animation sampled at the timeline's fps (docs/gltf.md).
#include "mien/gltf/gltf_export.h"

#include "mien/runtime/animate.h"
#include "mien/runtime/deform.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include <Eigen/Geometry>
#include <fmt/format.h>
#include <tiny_gltf.h>

#include "mien/runtime/forms.h"
#include "gltf_model.h"

namespace mien::runtime {
namespace {

using gltf_internal::BufferBuilder;

// Area-weighted vertex normals of the neutral mesh; vertices on no face (or only on degenerate
// faces) get +z, the face's forward direction, because NORMAL must be unit length everywhere.
std::vector<float> VertexNormals(const Positions& v, const std::vector<std::vector<int>>& faces) {
  Positions n = Positions::Zero(v.rows(), 3);
  for (const auto& face : faces) {
    Eigen::Vector3d p0 = v.row(face[0]).transpose();
    for (size_t k = 1; k + 1 < face.size(); ++k) {
      Eigen::Vector3d e1 = v.row(face[k]).transpose() - p0;
      Eigen::Vector3d e2 = v.row(face[k + 1]).transpose() - p0;
      Eigen::Vector3d cross = e1.cross(e2);
      for (int corner : {face[0], face[k], face[k + 1]}) n.row(corner) += cross.transpose();
    }
  }
  std::vector<float> out(size_t(v.rows()) * 3);
  for (Eigen::Index i = 0; i < v.rows(); ++i) {
    Eigen::Vector3d d = n.row(i).transpose();
    double len = d.norm();
    d = len > 1e-12 ? Eigen::Vector3d(d / len) : Eigen::Vector3d::UnitZ();
    for (int c = 0; c < 3; ++c) out[size_t(i) * 3 + c] = float(d(c));
  }
  return out;
}

bool CheckMesh(const Mesh& mesh, const AuModel& model, std::string& error) {
  if (mesh.vertices.rows() == 0 || mesh.faces.empty()) {
    error = "glTF export needs a mesh with vertices and faces";
    return false;
  }
  if (!mesh.vertices.allFinite()) {
    error = "glTF export: the mesh has non-finite vertex coordinates";
    return false;
  }
  if (!(mesh.mm_per_unit > 0) || !std::isfinite(mesh.mm_per_unit)) {
    error = fmt::format("glTF export: invalid mesh scale mm_per_unit = {}", mesh.mm_per_unit);
    return false;
  }
  if (std::abs(mesh.mm_per_unit - model.mm_per_unit) > 1e-9 * mesh.mm_per_unit) {
    error = fmt::format("glTF export: mesh units ({} mm per unit) differ from the AU model's ({} mm per unit)",
                        mesh.mm_per_unit, model.mm_per_unit);
    return false;
  }
  const long long vertex_count = mesh.vertices.rows();
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    const auto& face = mesh.faces[f];
    if (face.size() < 3) {
      error = fmt::format("glTF export: face {} has {} vertices (at least 3 needed)", f, face.size());
      return false;
    }
    for (int index : face) {
      if (index < 0 || index >= vertex_count) {
        error = fmt::format("glTF export: face {} refers to vertex {} (mesh has {})", f, index, vertex_count);
        return false;
      }
    }
  }
  if (vertex_count > std::numeric_limits<uint32_t>::max() / 4) {
    error = "glTF export: too many vertices";
    return false;
  }
  return true;
}

}  // namespace

bool ExportGltf(const Timeline& input, const Mesh& mesh, const AuModel& model, const GltfOptions& options,
                std::string& bytes, std::string& error) {
  Timeline storage;
  const Timeline& timeline = CombineSpeech(input, storage);  // Speech and expressions: docs/visemes.md.
  bytes.clear();
  if (!CheckMesh(mesh, model, error)) return false;
  if (options.track < 0 || size_t(options.track) >= timeline.tracks.size()) {
    error = fmt::format("glTF export: track {} does not exist (the timeline has {} track{})", options.track,
                        timeline.tracks.size(), timeline.tracks.size() == 1 ? "" : "s");
    return false;
  }
  if (!(timeline.fps > 0) || !std::isfinite(timeline.fps) || !std::isfinite(timeline.duration) ||
      timeline.duration < 0) {
    error = fmt::format("glTF export: invalid timeline clock (fps {}, duration {})", timeline.fps, timeline.duration);
    return false;
  }
  const Track& track = timeline.tracks[size_t(options.track)];
  // glTF lengths are metres.
  const double scale = mesh.mm_per_unit / 1000.0;
  const Eigen::Index vertex_count = mesh.vertices.rows();

  tinygltf::Model document;
  document.asset.version = "2.0";
  document.asset.generator = "Mien 0.1.0 (mien_gltf)";
  BufferBuilder buffer(document, 0);
  std::vector<float> positions(size_t(vertex_count) * 3);
  for (Eigen::Index i = 0; i < vertex_count; ++i)
    for (int c = 0; c < 3; ++c) positions[size_t(i) * 3 + c] = float(mesh.vertices(i, c) * scale);
  tinygltf::Primitive primitive;
  primitive.mode = TINYGLTF_MODE_TRIANGLES;
  primitive.attributes["POSITION"] = buffer.AddVec3(positions, TINYGLTF_TARGET_ARRAY_BUFFER);
  primitive.attributes["NORMAL"] =
      buffer.AddVec3(VertexNormals(mesh.vertices, mesh.faces), TINYGLTF_TARGET_ARRAY_BUFFER);

  // Morph targets: one per unit the track drives (the binding of mien/runtime/animate.h, as
  // `mien render` moves the model), in the order of the channels that drive them; a channel with
  // no unit in the model has nothing to move and is left out.
  std::vector<const AuUnit*> units;
  for (const AuUnit& unit : model.units_list) units.push_back(&unit);
  UnitDrive drive(model, units, track);
  const std::vector<size_t> driven = drive.DrivenInChannelOrder();
  tinygltf::Value::Array target_names;
  for (size_t u : driven) {
    const AuUnit& unit = *units[u];
    // A sampled unit carries its own displacement (and screw), the paper's forms are evaluated.
    Positions field = UnitField(unit, mesh.vertices, 1.0);
    if (!field.allFinite()) {
      error = fmt::format("glTF export: the model's {} unit gives non-finite displacements", UnitName(unit));
      return false;
    }
    std::vector<float> xyz(size_t(vertex_count) * 3);
    for (Eigen::Index i = 0; i < vertex_count; ++i)
      for (int c = 0; c < 3; ++c) xyz[size_t(i) * 3 + c] = float(field(i, c) * scale);
    primitive.targets.push_back({{"POSITION", buffer.AddVec3(xyz, TINYGLTF_TARGET_ARRAY_BUFFER)}});
    target_names.emplace_back(UnitName(unit));
  }

  std::vector<uint32_t> indices;
  for (const auto& face : mesh.faces)
    for (size_t k = 1; k + 1 < face.size(); ++k)
      for (int corner : {face[0], face[k], face[k + 1]}) indices.push_back(uint32_t(corner));
  primitive.indices = buffer.AddIndices(indices, vertex_count);

  tinygltf::Mesh gltf_mesh;
  gltf_mesh.name = "face";
  if (!primitive.targets.empty()) {
    gltf_mesh.weights.assign(primitive.targets.size(), 0.0);
    gltf_mesh.extras = tinygltf::Value(tinygltf::Value::Object{{"targetNames", tinygltf::Value(target_names)}});
  }
  gltf_mesh.primitives.push_back(std::move(primitive));
  document.meshes.push_back(std::move(gltf_mesh));

  tinygltf::Node node;
  node.name = track.speaker.empty() ? std::string("face") : track.speaker;
  node.mesh = 0;
  document.nodes.push_back(std::move(node));
  tinygltf::Scene scene;
  scene.nodes.push_back(0);
  document.scenes.push_back(std::move(scene));
  document.defaultScene = 0;

  // A weights channel needs targets; with none the file is a still mesh.
  if (!driven.empty()) {
    const int frames = timeline.frame_count();
    // A weights array past 2^28 floats (1 GiB) is a runaway duration, not an animation.
    if (frames < 1 || double(frames) * double(driven.size()) > double(1 << 28)) {
      error = fmt::format("glTF export: {} frames x {} targets is too large to export", frames, driven.size());
      return false;
    }
    std::vector<float> times(static_cast<size_t>(frames));
    std::vector<float> weights;
    weights.reserve(size_t(frames) * driven.size());
    for (int f = 0; f < frames; ++f) {
      times[size_t(f)] = float(f / timeline.fps);
      for (size_t u : driven) {
        double value = drive.RawValue(timeline, f, u);
        if (!std::isfinite(value)) {
          error = fmt::format("glTF export: unit {} has a non-finite value at frame {}", UnitName(*units[u]), f);
          return false;
        }
        weights.push_back(float(value));
      }
    }
    tinygltf::AnimationSampler sampler;
    sampler.input = buffer.AddScalars(times, true);
    sampler.output = buffer.AddScalars(weights, false);
    sampler.interpolation = "LINEAR";
    tinygltf::AnimationChannel channel;
    channel.sampler = 0;
    channel.target_node = 0;
    channel.target_path = "weights";
    tinygltf::Animation animation;
    animation.name = gltf_internal::AnimationName(timeline.source);
    animation.samplers.push_back(std::move(sampler));
    animation.channels.push_back(std::move(channel));
    document.animations.push_back(std::move(animation));
  }

  if (options.binary && document.buffers[0].data.size() > std::numeric_limits<uint32_t>::max() / 2) {
    error = "glTF export: the buffer is too large for a .glb (4 GiB limit)";
    return false;
  }
  std::string write_error;
  if (!gltf_internal::WriteModel(document, options.binary, bytes, write_error)) {
    error = "glTF export: " + write_error;
    bytes.clear();
    return false;
  }
  return true;
}

}  // namespace mien::runtime
