// The timeline onto a user's glTF rig: the file is bounded and checked (sizes, counts, nesting,
// buffer views) before tinygltf parses it, read with tinygltf, given one new animation of its
// ARKit-named morph targets and its head joint, and written back with tinygltf.
#include "mien/gltf/gltf_rig.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <map>
#include <set>

#include <Eigen/Geometry>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <tiny_gltf.h>

#include "mien/base/file_io.h"
#include "mien/base/json_sax.h"
#include "gltf_model.h"

namespace mien::runtime {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr uint32_t kGlbMagic = 0x46546C67;  // "glTF"
constexpr uint32_t kChunkJson = 0x4E4F534A;

using gltf_internal::ReadU32;

std::string Lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// nlohmann's parse errors and tinygltf's messages quote bytes of the file, which may be any bytes:
// those outside ASCII are written as \xNN so that the message stays valid UTF-8.
std::string EscapeBytes(const std::string& text) {
  std::string out;
  for (unsigned char c : text) out += c < 0x80 ? std::string(1, char(c)) : fmt::format("\\x{:02X}", c);
  return out;
}

std::string MiB(size_t bytes) { return fmt::format("{} MiB", bytes >> 20); }

// What one load of the rig collects: its messages and whether an error is among them.
struct Report {
  std::vector<RigMessage> messages;
  bool failed = false;
  void Error(DiagKind kind, std::string message) {
    messages.push_back({kind, std::move(message)});
    failed = true;
  }
  void Warn(DiagKind kind, std::string message) { messages.push_back({kind, std::move(message)}); }
};

// The JSON of the rig: a .glb's JSON chunk (header and chunk checked) or the whole .gltf text.
bool JsonText(const std::string& bytes, const RigLimits& limits, bool& glb, std::string& text, Report& report) {
  glb = bytes.size() >= 4 && ReadU32(bytes, 0) == kGlbMagic;
  if (!glb) {
    if (bytes.size() > limits.max_json_bytes) {
      report.Error(DiagKind::RigTooLarge, fmt::format("the glTF JSON is {} bytes; the limit is {} ({})", bytes.size(),
                                                      limits.max_json_bytes, MiB(limits.max_json_bytes)));
      return false;
    }
    text = bytes;
    return true;
  }
  if (bytes.size() < 20) {
    report.Error(DiagKind::RigUnreadable,
                 fmt::format("the GLB file is {} bytes, shorter than its 20-byte header", bytes.size()));
    return false;
  }
  uint32_t version = ReadU32(bytes, 4), length = ReadU32(bytes, 8), json_length = ReadU32(bytes, 12);
  if (version != 2) {
    report.Error(DiagKind::RigUnreadable, fmt::format("the GLB container is version {}, not 2 (glTF 2.0)", version));
    return false;
  }
  if (length > bytes.size() || length < 20) {
    report.Error(DiagKind::RigUnreadable,
                 fmt::format("the GLB header gives a length of {} bytes, but the file has {}", length, bytes.size()));
    return false;
  }
  if (ReadU32(bytes, 16) != kChunkJson || json_length > length - 20) {
    report.Error(DiagKind::RigUnreadable, "the GLB file's first chunk is not a JSON chunk within the file");
    return false;
  }
  if (json_length > limits.max_json_bytes) {
    report.Error(DiagKind::RigTooLarge, fmt::format("the GLB's JSON chunk is {} bytes; the limit is {} ({})",
                                                    json_length, limits.max_json_bytes, MiB(limits.max_json_bytes)));
    return false;
  }
  text = bytes.substr(20, json_length);
  return true;
}

size_t ArraySize(const json& doc, const char* key) {
  auto it = doc.find(key);
  return it != doc.end() && it->is_array() ? it->size() : 0;
}

// An unsigned integer member of `object`, or `fallback` when it is absent or not one.
double Number(const json& object, const char* key, double fallback) {
  auto it = object.find(key);
  return it != object.end() && it->is_number() ? it->get<double>() : fallback;
}

// The counts and the structure tinygltf relies on without checking, on the JSON before tinygltf
// parses it: a buffer view past its buffer makes it read out of bounds (its images), extensions it
// does not keep would be lost on writing.
bool PreCheck(const json& doc, const RigLimits& limits, Report& report) {
  if (!doc.is_object()) {
    report.Error(DiagKind::RigUnreadable, "the glTF JSON is not an object");
    return false;
  }
  struct Count {
    const char* key;
    size_t limit;
  };
  for (const Count& c : {Count{"nodes", limits.max_nodes}, Count{"meshes", limits.max_meshes},
                         Count{"accessors", limits.max_accessors}}) {
    size_t n = ArraySize(doc, c.key);
    if (n > c.limit) {
      report.Error(DiagKind::RigTooLarge, fmt::format("the file has {} {}; the limit is {}", n, c.key, c.limit));
      return false;
    }
  }
  size_t targets = 0;
  if (auto meshes = doc.find("meshes"); meshes != doc.end() && meshes->is_array())
    for (const json& mesh : *meshes) {
      if (!mesh.is_object() || !mesh.contains("primitives") || !mesh["primitives"].is_array()) continue;
      for (const json& primitive : mesh["primitives"])
        if (primitive.is_object() && primitive.contains("targets") && primitive["targets"].is_array())
          targets += primitive["targets"].size();
    }
  if (targets > limits.max_morph_targets) {
    report.Error(DiagKind::RigTooLarge,
                 fmt::format("the file has {} morph targets over all its primitives; the limit is {}", targets,
                             limits.max_morph_targets));
    return false;
  }
  for (const char* key : {"accessors", "bufferViews", "buffers", "samplers", "skins"}) {
    auto list = doc.find(key);
    if (list == doc.end() || !list->is_array()) continue;
    for (size_t i = 0; i < list->size(); ++i) {
      const json& object = (*list)[i];
      if (object.is_object() && object.contains("extensions") && object["extensions"].is_object() &&
          !object["extensions"].empty()) {
        report.Error(DiagKind::RigUnsupported,
                     fmt::format("{}[{}] has the extension {}, which the glTF library (tinygltf 2.7) does not keep on "
                                 "{}; the output would lose it",
                                 key, i, object["extensions"].begin().key(), key));
        return false;
      }
    }
  }
  if (auto animations = doc.find("animations"); animations != doc.end() && animations->is_array())
    for (size_t a = 0; a < animations->size(); ++a) {
      const json& animation = (*animations)[a];
      if (!animation.is_object() || !animation.contains("samplers") || !animation["samplers"].is_array()) continue;
      for (size_t s = 0; s < animation["samplers"].size(); ++s) {
        const json& sampler = animation["samplers"][s];
        if (sampler.is_object() && sampler.contains("extensions") && !sampler["extensions"].empty()) {
          report.Error(DiagKind::RigUnsupported,
                       fmt::format("animations[{}].samplers[{}] has extensions, which the glTF library (tinygltf 2.7) "
                                   "does not keep; the output would lose them",
                                   a, s));
          return false;
        }
      }
    }
  const size_t buffer_count = ArraySize(doc, "buffers");
  if (auto views = doc.find("bufferViews"); views != doc.end() && views->is_array())
    for (size_t v = 0; v < views->size(); ++v) {
      const json& view = (*views)[v];
      if (!view.is_object()) continue;  // tinygltf refuses it with its own message.
      double buffer = Number(view, "buffer", -1), offset = Number(view, "byteOffset", 0),
             length = Number(view, "byteLength", 0);
      if (buffer < 0 || buffer >= double(buffer_count) || buffer != std::floor(buffer)) {
        report.Error(DiagKind::RigUnreadable,
                     fmt::format("bufferViews[{}] names buffer {}, but the file has {} buffer{}", v, buffer,
                                 buffer_count, buffer_count == 1 ? "" : "s"));
        return false;
      }
      double buffer_length = Number(doc["buffers"][size_t(buffer)], "byteLength", 0);
      if (!(length >= 1) || !(offset >= 0) || offset + length > buffer_length) {
        report.Error(DiagKind::RigUnreadable,
                     fmt::format("bufferViews[{}] covers bytes {} to {} of buffer {}, which has {}", v, offset,
                                 offset + length, buffer, buffer_length));
        return false;
      }
    }
  return true;
}

// tinygltf's file access for the files a .gltf names (external buffers): bounded reads through
// ReadFileLimited, no writes; a file over the budget is remembered so that it is reported as a limit.
struct FileBudget {
  size_t left = 0;
  size_t limit = 0;
  bool exceeded = false;
  // The rig's folder, canonical: a downloaded .gltf may name any path as a buffer ("/home/me/.ssh/
  // id_rsa", "../../secret"), which would be copied into the output; only files inside it are read.
  fs::path root;
};

bool FileExists(const std::string& path, void*) {
  std::error_code ec;
  return fs::is_regular_file(path, ec);
}
std::string ExpandFilePath(const std::string& path, void*) { return path; }
bool ReadWholeFile(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* user) {
  FileBudget& budget = *static_cast<FileBudget*>(user);
  std::error_code ec;
  fs::path file = fs::weakly_canonical(fs::absolute(path, ec), ec);
  fs::path inside = file.lexically_relative(budget.root);
  if (ec || inside.empty() || *inside.begin() == "..") {
    if (err) *err += fmt::format("it names '{}', which is outside the rig's folder\n", path);
    return false;
  }
  std::string bytes;
  ReadError e = ReadFileLimited(path, bytes, budget.left);
  if (e != ReadError::None) {
    if (e == ReadError::TooLarge) budget.exceeded = true;
    if (err) *err += fmt::format("cannot read '{}': {}\n", path, ReadErrorText(e, budget.left));
    return false;
  }
  budget.left -= bytes.size();
  out->assign(bytes.begin(), bytes.end());
  return true;
}
bool WriteWholeFile(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
  if (err) *err += "the rig reader writes no files\n";
  return false;
}

// tinygltf's messages end in newlines and may repeat; the first line is the reason. They quote
// URIs after percent-decoding, which can be any bytes, so they are escaped as the parser's are.
std::string FirstLine(const std::string& text) {
  std::string line = EscapeBytes(text.substr(0, text.find('\n')));
  while (!line.empty() && std::isspace(static_cast<unsigned char>(line.back()))) line.pop_back();
  return line.empty() ? std::string("the glTF library could not read it") : line;
}

// Checks what the animation will index after tinygltf's load: nodes, children (a forest),
// scenes, meshes and their morph targets.
bool PostCheck(const tinygltf::Model& model, std::vector<int>& parent, Report& report) {
  const int nodes = int(model.nodes.size());
  parent.assign(size_t(nodes), -1);
  for (int n = 0; n < nodes; ++n) {
    const tinygltf::Node& node = model.nodes[size_t(n)];
    if (node.mesh < -1 || node.mesh >= int(model.meshes.size())) {
      report.Error(DiagKind::RigUnreadable, fmt::format("nodes[{}] names mesh {}, but the file has {} meshes", n,
                                                        node.mesh, model.meshes.size()));
      return false;
    }
    for (int child : node.children) {
      if (child < 0 || child >= nodes || child == n || parent[size_t(child)] != -1) {
        report.Error(DiagKind::RigUnreadable,
                     fmt::format("nodes[{}] has child {}, which is not a node of its own (the nodes must form trees)",
                                 n, child));
        return false;
      }
      parent[size_t(child)] = n;
    }
  }
  // A cycle has no root: walking up from any of its nodes takes more steps than there are nodes.
  for (int n = 0; n < nodes; ++n) {
    int steps = 0;
    for (int at = n; at != -1; at = parent[size_t(at)])
      if (++steps > nodes) {
        report.Error(DiagKind::RigUnreadable, fmt::format("nodes[{}] is its own ancestor", n));
        return false;
      }
  }
  for (size_t s = 0; s < model.scenes.size(); ++s)
    for (int n : model.scenes[s].nodes)
      if (n < 0 || n >= nodes) {
        report.Error(DiagKind::RigUnreadable,
                     fmt::format("scenes[{}] names node {}, but the file has {}", s, n, nodes));
        return false;
      }
  for (size_t m = 0; m < model.meshes.size(); ++m) {
    const tinygltf::Mesh& mesh = model.meshes[m];
    for (size_t p = 0; p < mesh.primitives.size(); ++p)
      if (mesh.primitives[p].targets.size() != mesh.primitives[0].targets.size()) {
        report.Error(
            DiagKind::RigUnreadable,
            fmt::format("meshes[{}] has primitives with {} and {} morph targets (glTF asks for the same number)", m,
                        mesh.primitives[0].targets.size(), mesh.primitives[p].targets.size()));
        return false;
      }
  }
  return true;
}

// The names of mesh `mesh`'s morph targets: mesh.extras.targetNames (where Blender, three.js and
// most exporters put them), else the first primitive's extras.targetNames, else the name of each
// target's POSITION accessor (glTF Tools for Unity names them there); "" where none is given.
std::vector<std::string> TargetNames(const tinygltf::Model& model, const tinygltf::Mesh& mesh, size_t count) {
  std::vector<std::string> names(count);
  for (const tinygltf::Value* extras : {&mesh.extras, mesh.primitives.empty() ? nullptr : &mesh.primitives[0].extras}) {
    if (!extras || !extras->IsObject() || !extras->Has("targetNames")) continue;
    const tinygltf::Value& list = extras->Get("targetNames");
    if (!list.IsArray()) continue;
    for (size_t k = 0; k < count && k < list.ArrayLen(); ++k)
      if (list.Get(int(k)).IsString()) names[k] = list.Get(int(k)).Get<std::string>();
    return names;
  }
  for (size_t k = 0; k < count; ++k) {
    const std::map<std::string, int>& target = mesh.primitives[0].targets[k];
    auto position = target.find("POSITION");
    if (position != target.end() && position->second >= 0 && size_t(position->second) < model.accessors.size())
      names[k] = model.accessors[size_t(position->second)].name;
  }
  return names;
}

Eigen::Quaterniond NodeRotation(const tinygltf::Node& node) {
  if (node.matrix.size() == 16) {
    Eigen::Matrix3d m;
    for (int c = 0; c < 3; ++c)
      for (int r = 0; r < 3; ++r) m(r, c) = node.matrix[size_t(c * 4 + r)];
    for (int c = 0; c < 3; ++c)
      if (m.col(c).norm() > 0) m.col(c).normalize();
    return Eigen::Quaterniond(m).normalized();
  }
  if (node.rotation.size() == 4)
    return Eigen::Quaterniond(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]).normalized();
  return Eigen::Quaterniond::Identity();
}

// Replaces the head node's matrix by its translation, rotation and scale (an animated node may not
// have a matrix); false when the matrix has shear or a reflection, which TRS cannot hold.
bool MatrixToTrs(tinygltf::Node& node, std::string& why) {
  if (node.matrix.size() != 16) return true;
  Eigen::Matrix3d m;
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) m(r, c) = node.matrix[size_t(c * 4 + r)];
  Eigen::Vector3d scale(m.col(0).norm(), m.col(1).norm(), m.col(2).norm());
  if (!m.allFinite() || scale.minCoeff() <= 0 || m.determinant() <= 0) {
    why = "its matrix is singular or mirrors";
    return false;
  }
  Eigen::Matrix3d r = m;
  for (int c = 0; c < 3; ++c) r.col(c) /= scale(c);
  if ((r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-4) {
    why = "its matrix has shear, which translation, rotation and scale cannot hold";
    return false;
  }
  Eigen::Quaterniond q(r);
  q.normalize();
  node.translation = {node.matrix[12], node.matrix[13], node.matrix[14]};
  node.rotation = {q.x(), q.y(), q.z(), q.w()};
  node.scale = {scale(0), scale(1), scale(2)};
  node.matrix.clear();
  return true;
}

bool IsHeadAu(int au) { return au >= 51 && au <= 56; }

// Percent-decoding of a URI path (glTF URIs are RFC 3986); invalid escapes are kept as they are.
std::string UriDecode(const std::string& uri) {
  std::string out;
  for (size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] == '%' && i + 2 < uri.size() && std::isxdigit(static_cast<unsigned char>(uri[i + 1])) &&
        std::isxdigit(static_cast<unsigned char>(uri[i + 2]))) {
      out += char(std::stoi(uri.substr(i + 1, 2), nullptr, 16));
      i += 2;
    } else {
      out += uri[i];
    }
  }
  return out;
}

std::string UriEncode(const std::string& path) {
  std::string out;
  for (unsigned char c : path) {
    if (std::isalnum(c) || std::strchr("-._~/!$&'()*+,;=:@", c)) out += char(c);
    else out += fmt::format("%{:02X}", c);
  }
  return out;
}

// An image URI relative to the rig's folder, made relative to the output's folder, so that a
// .gltf written elsewhere still finds its textures; data URIs, schemes and absolute paths as they are.
std::string RebaseUri(const std::string& uri, const fs::path& from, const fs::path& to) {
  if (uri.empty() || uri.rfind("data:", 0) == 0 || uri[0] == '/') return uri;
  size_t colon = uri.find(':'), slash = uri.find('/');
  if (colon != std::string::npos && (slash == std::string::npos || colon < slash)) return uri;
  std::error_code ec;
  fs::path a = fs::weakly_canonical(fs::absolute(from, ec), ec), b = fs::weakly_canonical(fs::absolute(to, ec), ec);
  if (ec || a == b) return uri;
  fs::path rel = (a / UriDecode(uri)).lexically_normal().lexically_relative(b);
  return rel.empty() ? uri : UriEncode(rel.generic_string());
}

std::string ShapeName(int shape) { return interop::ArkitName(shape); }

std::string ListText(const std::vector<std::string>& items, size_t shown) {
  std::string out;
  for (size_t i = 0; i < items.size() && i < shown; ++i) out += (i ? ", " : "") + items[i];
  if (items.size() > shown) out += fmt::format(" and {} more", items.size() - shown);
  return out;
}

}  // namespace

int RigTargetShape(const std::string& name) {
  int shape = interop::FindArkitShape(name);
  for (size_t i = 0; shape < 0 && i < name.size(); ++i)
    if (std::strchr(".:|_- ", name[i]) && i + 1 < name.size()) shape = interop::FindArkitShape(name.substr(i + 1));
  return shape;
}

bool RigJointNamed(const std::string& name, const char* joint) {
  std::string lower = Lower(name), word = joint;
  if (lower == word) return true;
  if (lower.size() <= word.size() || lower.compare(lower.size() - word.size(), word.size(), word) != 0) return false;
  return std::strchr(":_.|- ", lower[lower.size() - word.size() - 1]) != nullptr;
}

RigResult AnimateRig(const Timeline& input, const std::string& file_bytes, const interop::ArkitMapping& mapping,
                     const RigOptions& options) {
  RigResult result;
  Report report;
  auto finish = [&]() {
    result.messages = std::move(report.messages);
    result.ok = !report.failed;
    if (!result.ok) result.bytes.clear();
    return result;
  };
  const RigLimits& limits = options.limits;
  if (file_bytes.size() > limits.max_file_bytes) {
    report.Error(DiagKind::RigTooLarge, fmt::format("the file is {} bytes; the limit is {} ({})", file_bytes.size(),
                                                    limits.max_file_bytes, MiB(limits.max_file_bytes)));
    return finish();
  }
  Timeline storage;
  const Timeline& timeline = CombineSpeech(input, storage);  // Speech and expressions: docs/visemes.md.
  if (options.track < 0 || size_t(options.track) >= timeline.tracks.size()) {
    report.Error(DiagKind::ExportBadOption, fmt::format("track {} does not exist (the timeline has {} tracks)",
                                                        options.track, timeline.tracks.size()));
    return finish();
  }
  const Track& track = timeline.tracks[size_t(options.track)];

  // 1. Bounds and structure, before tinygltf sees the file.
  bool glb = false;
  std::string text;
  if (!JsonText(file_bytes, limits, glb, text, report)) return finish();
  {
    JsonDom dom;
    JsonDomOptions dom_options;
    dom_options.max_depth = limits.max_json_depth;
    JsonDomError dom_error;
    if (!ParseJsonDom(text, dom_options, dom.root(), dom_error)) {
      if (dom_error.kind == JsonDomError::Kind::Depth)
        report.Error(DiagKind::RigTooLarge,
                     fmt::format("the glTF JSON is nested deeper than {} levels (the limit)", limits.max_json_depth));
      else
        report.Error(DiagKind::RigUnreadable,
                     dom_error.byte ? fmt::format("the glTF JSON is malformed at byte {}: {}", dom_error.byte,
                                                  EscapeBytes(dom_error.message))
                                    : fmt::format("the glTF JSON is malformed: {}", EscapeBytes(dom_error.message)));
      return finish();
    }
    if (!PreCheck(dom.root(), limits, report)) return finish();
  }

  // 2. tinygltf reads it, external buffers through the bounded callbacks.
  tinygltf::Model model;
  {
    tinygltf::TinyGLTF loader;
    std::error_code ec;
    FileBudget budget{limits.max_external_bytes, limits.max_external_bytes, false, {}};
    budget.root = fs::weakly_canonical(fs::absolute(fs::path(options.rig_path).parent_path(), ec), ec);
    loader.SetFsCallbacks({&FileExists, &ExpandFilePath, &ReadWholeFile, &WriteWholeFile, &budget});
    loader.SetImageLoader(&gltf_internal::KeepImageBytes, nullptr);
    std::string err, warn;
    std::string base_dir = fs::path(options.rig_path).parent_path().string();
    if (base_dir.empty()) base_dir = ".";
    bool loaded = glb ? loader.LoadBinaryFromMemory(&model, &err, &warn,
                                                    reinterpret_cast<const unsigned char*>(file_bytes.data()),
                                                    static_cast<unsigned int>(file_bytes.size()), base_dir)
                      : loader.LoadASCIIFromString(&model, &err, &warn, text.data(),
                                                   static_cast<unsigned int>(text.size()), base_dir);
    if (budget.exceeded) {
      report.Error(DiagKind::RigTooLarge, fmt::format("the files it names hold more than {} ({} bytes), the limit",
                                                      MiB(limits.max_external_bytes), limits.max_external_bytes));
      return finish();
    }
    if (!loaded) {
      report.Error(DiagKind::RigUnreadable, FirstLine(err));
      return finish();
    }
  }
  std::vector<int> parent;
  if (!PostCheck(model, parent, report)) return finish();

  // 3. Which ARKit shape each morph target stands for.
  std::vector<std::vector<int>> shapes(model.meshes.size());
  std::set<int> rig_shapes;
  std::vector<std::string> unnamed;
  for (size_t m = 0; m < model.meshes.size(); ++m) {
    const tinygltf::Mesh& mesh = model.meshes[m];
    size_t count = mesh.primitives.empty() ? 0 : mesh.primitives[0].targets.size();
    std::vector<std::string> names = TargetNames(model, mesh, count);
    for (size_t k = 0; k < count; ++k) {
      int shape = RigTargetShape(names[k]);
      shapes[m].push_back(shape);
      if (shape >= 0) rig_shapes.insert(shape);
      else
        unnamed.push_back(fmt::format("{}:{}", mesh.name.empty() ? fmt::format("meshes[{}]", m) : mesh.name,
                                      names[k].empty() ? fmt::format("target {}", k) : names[k]));
    }
  }

  // 4. The head joint, when the track turns the head.
  bool turns_head =
      std::any_of(track.channels.begin(), track.channels.end(), [](const Channel& c) { return IsHeadAu(c.au); });
  int head = -1;
  if (!options.head_node.empty()) {
    for (size_t n = 0; n < model.nodes.size() && head < 0; ++n)
      if (model.nodes[n].name == options.head_node) head = int(n);
    if (head < 0) {
      report.Error(DiagKind::RigHeadNotFound,
                   fmt::format("--rig-head '{}' names no node of the file", options.head_node));
      return finish();
    }
  } else if (turns_head) {
    for (const char* joint : {"head", "neck"}) {
      std::vector<std::string> candidates;
      for (size_t n = 0; n < model.nodes.size(); ++n)
        if (RigJointNamed(model.nodes[n].name, joint)) {
          if (head < 0) head = int(n);
          candidates.push_back("'" + model.nodes[n].name + "'");
        }
      if (candidates.size() > 1)
        report.Warn(
            DiagKind::RigHeadAmbiguous,
            fmt::format("{} nodes are named like a {} joint ({}); the head AUs turn the first, nodes[{}] (--rig-head "
                        "NODE picks another)",
                        candidates.size(), joint, ListText(candidates, 8), head));
      if (head >= 0) break;
    }
  }
  if (head >= 0 && turns_head) {
    std::string why;
    if (!MatrixToTrs(model.nodes[size_t(head)], why)) {
      report.Error(DiagKind::RigHeadNotFound,
                   fmt::format("the head joint '{}' cannot be animated: {}", model.nodes[size_t(head)].name, why));
      return finish();
    }
    result.head_node = model.nodes[size_t(head)].name;
  }

  // 5. The channels that reach nothing, and the targets no ARKit name reaches.
  std::vector<std::string> unreached;
  bool any_reached = false;
  for (const Channel& channel : track.channels) {
    if (IsHeadAu(channel.au)) {
      if (head >= 0) any_reached = true;
      else unreached.push_back(channel.Name() + " (no head joint)");
      continue;
    }
    if (channel.au == 57 || channel.au == 58) {
      unreached.push_back(channel.Name() + " (a translation, which a joint rotation cannot show)");
      continue;
    }
    std::vector<std::string> missing;
    bool reached = false, mapped = false;
    for (const interop::ArkitMappingRow& row : mapping.rows) {
      if (row.au != channel.au || !interop::MappingSideMatches(row.side, channel.side)) continue;
      mapped = true;
      if (rig_shapes.count(row.shape)) reached = true;
      else if (std::find(missing.begin(), missing.end(), ShapeName(row.shape)) == missing.end())
        missing.push_back(ShapeName(row.shape));
    }
    if (reached) any_reached = true;
    else
      unreached.push_back(channel.Name() +
                          (mapped ? " (no target " + ListText(missing, 4) + ")" : " (no ARKit shape)"));
  }
  if (!unreached.empty())
    report.Warn(DiagKind::RigChannelsUnmatched,
                fmt::format("{} of track {}'s channels {} nothing in the rig and {} left out: {}", unreached.size(),
                            options.track, unreached.size() == 1 ? "reaches" : "reach",
                            unreached.size() == 1 ? "is" : "are", ListText(unreached, 64)));
  if (!unnamed.empty())
    report.Warn(DiagKind::RigTargetsUnmatched,
                fmt::format("{} morph target{} of the rig {} no ARKit name and {} at {} rest weight: {}",
                            unnamed.size(), unnamed.size() == 1 ? "" : "s", unnamed.size() == 1 ? "has" : "have",
                            unnamed.size() == 1 ? "stays" : "stay", unnamed.size() == 1 ? "its" : "their",
                            ListText(unnamed, 32)));

  // 6. The animation: the meshes with ARKit targets that some node shows, and the head.
  std::vector<size_t> animated;
  for (size_t m = 0; m < model.meshes.size(); ++m) {
    bool named = std::any_of(shapes[m].begin(), shapes[m].end(), [](int s) { return s >= 0; });
    bool shown = std::any_of(model.nodes.begin(), model.nodes.end(),
                             [&](const tinygltf::Node& node) { return node.mesh == int(m); });
    if (named && shown) animated.push_back(m);
  }
  const bool animate_head = head >= 0 && turns_head;
  if ((!any_reached || (animated.empty() && !animate_head))) {
    report.Error(DiagKind::RigNothingToAnimate,
                 rig_shapes.empty() && head < 0
                     ? std::string("no morph target of the rig has an ARKit name and it has no head joint")
                     : fmt::format("none of track {}'s {} channels reaches a morph target or the head joint of the rig",
                                   options.track, track.channels.size()));
    return finish();
  }
  const int frames = timeline.frame_count();
  double values = 0;
  for (size_t m : animated) values += double(shapes[m].size());
  if (animate_head) values += 4;
  if (frames < 1 || double(frames) * values > limits.max_animation_values) {
    report.Error(DiagKind::OutputTooLarge,
                 fmt::format("{} frames x {} animated values is more than the limit of {} for the rig's animation",
                             frames, values, limits.max_animation_values));
    return finish();
  }
  std::vector<float> times(static_cast<size_t>(frames));
  std::vector<std::vector<float>> weights(animated.size());
  std::vector<float> rotations;
  Eigen::Quaterniond parent_world = Eigen::Quaterniond::Identity(), rest = Eigen::Quaterniond::Identity();
  if (animate_head) {
    for (int at = parent[size_t(head)]; at != -1; at = parent[size_t(at)])
      parent_world = NodeRotation(model.nodes[size_t(at)]) * parent_world;
    rest = NodeRotation(model.nodes[size_t(head)]);
  }
  const interop::LiveLinkAngles& a = options.angles;
  Eigen::Quaterniond previous = rest;
  for (int f = 0; f < frames; ++f) {
    const double t = f / timeline.fps;
    times[size_t(f)] = float(t);
    auto value = [&](const Channel& c) { return std::clamp(EvaluateChannel(c, t, timeline.blend), 0.0, 1.0); };
    std::array<double, interop::kArkitShapeCount> arkit = interop::ApplyArkitMapping(mapping, track, value);
    for (size_t i = 0; i < animated.size(); ++i) {
      const tinygltf::Mesh& mesh = model.meshes[animated[i]];
      for (size_t k = 0; k < shapes[animated[i]].size(); ++k) {
        int s = shapes[animated[i]][k];
        double rest_weight = k < mesh.weights.size() ? mesh.weights[k] : 0.0;
        weights[i].push_back(float(s >= 0 ? arkit[size_t(s)] : rest_weight));
      }
    }
    if (animate_head) {
      const interop::HeadTurn h = interop::HeadTurnAt(track, t, timeline.blend, a);
      // glTF's scene: +Y up, the front faces +Z, so the character's left is +X. Turning left
      // (AU51) is +yaw about Y, looking down (AU54) is +pitch about X, tilting to the left
      // shoulder (AU55) is -roll about Z; the angles are the Live Link export's.
      Eigen::Quaterniond turn = Eigen::AngleAxisd(h.yaw, Eigen::Vector3d::UnitY()) *
                                Eigen::AngleAxisd(h.pitch, Eigen::Vector3d::UnitX()) *
                                Eigen::AngleAxisd(-h.roll, Eigen::Vector3d::UnitZ());
      // The turn about the scene's axes, in the joint's parent frame, then the joint's rest.
      Eigen::Quaterniond q = (parent_world.inverse() * turn * parent_world * rest).normalized();
      if (q.dot(previous) < 0) q.coeffs() = -q.coeffs();  // The short way between keys.
      previous = q;
      for (double c : {q.x(), q.y(), q.z(), q.w()}) rotations.push_back(float(c));
    }
  }

  gltf_internal::BufferBuilder buffer(model, 0);
  tinygltf::Animation animation;
  animation.name = gltf_internal::AnimationName(timeline.source);
  const int time_input = buffer.AddScalars(times, true);
  auto add_channel = [&](int output, int node, const char* path) {
    tinygltf::AnimationSampler sampler;
    sampler.input = time_input;
    sampler.output = output;
    sampler.interpolation = "LINEAR";
    animation.samplers.push_back(std::move(sampler));
    tinygltf::AnimationChannel channel;
    channel.sampler = int(animation.samplers.size()) - 1;
    channel.target_node = node;
    channel.target_path = path;
    animation.channels.push_back(std::move(channel));
  };
  for (size_t i = 0; i < animated.size(); ++i) {
    const int output = buffer.AddScalars(weights[i], false);
    for (size_t n = 0; n < model.nodes.size(); ++n)
      if (model.nodes[n].mesh == int(animated[i])) add_channel(output, int(n), "weights");
    result.matched_targets +=
        size_t(std::count_if(shapes[animated[i]].begin(), shapes[animated[i]].end(), [](int s) { return s >= 0; }));
  }
  result.animated_meshes = animated.size();
  if (animate_head) add_channel(buffer.AddVec4(rotations), head, "rotation");
  model.animations.push_back(std::move(animation));

  // 7. Every buffer embedded (a .glb's first in its BIN chunk), images where they were.
  for (tinygltf::Buffer& b : model.buffers) b.uri.clear();
  fs::path rig_dir = fs::path(options.rig_path).parent_path(), out_dir = fs::path(options.output_path).parent_path();
  for (tinygltf::Image& image : model.images) image.uri = RebaseUri(image.uri, rig_dir, out_dir);
  if (options.binary && model.buffers[0].data.size() > std::numeric_limits<uint32_t>::max() / 2) {
    report.Error(DiagKind::OutputTooLarge, "the rig's buffer is too large for a .glb (4 GiB limit)");
    return finish();
  }
  std::string error;
  if (!gltf_internal::WriteModel(model, options.binary, result.bytes, error))
    report.Error(DiagKind::OutputNotWritable, error);
  return finish();
}

}  // namespace mien::runtime
