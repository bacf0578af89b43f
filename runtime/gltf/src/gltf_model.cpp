// Buffer building and writing over tinygltf, shared by gltf_export.cpp and gltf_rig.cpp.
#include "gltf_model.h"

#include <algorithm>
#include <cstring>
#include <limits>
#include <sstream>
#include <string_view>

#include <nlohmann/json.hpp>

#include "mien/base/base64.h"

namespace mien::runtime::gltf_internal {

BufferBuilder::BufferBuilder(tinygltf::Model& model, int buffer) : model_(model), buffer_(buffer) {
  if (model_.buffers.empty()) {
    model_.buffers.emplace_back();
    buffer_ = 0;
  }
}

int BufferBuilder::AddVec3(const std::vector<float>& xyz, int target) {
  std::vector<double> lo(3, std::numeric_limits<double>::infinity());
  std::vector<double> hi(3, -std::numeric_limits<double>::infinity());
  for (size_t i = 0; i < xyz.size(); ++i) {
    lo[i % 3] = std::min<double>(lo[i % 3], xyz[i]);
    hi[i % 3] = std::max<double>(hi[i % 3], xyz[i]);
  }
  int view = AddView(xyz.data(), xyz.size() * sizeof(float), target);
  return AddAccessor(view, TINYGLTF_COMPONENT_TYPE_FLOAT, xyz.size() / 3, TINYGLTF_TYPE_VEC3, lo, hi);
}

int BufferBuilder::AddVec4(const std::vector<float>& xyzw) {
  int view = AddView(xyzw.data(), xyzw.size() * sizeof(float), -1);
  return AddAccessor(view, TINYGLTF_COMPONENT_TYPE_FLOAT, xyzw.size() / 4, TINYGLTF_TYPE_VEC4, {}, {});
}

int BufferBuilder::AddScalars(const std::vector<float>& values, bool with_bounds) {
  int view = AddView(values.data(), values.size() * sizeof(float), -1);
  if (!with_bounds || values.empty())
    return AddAccessor(view, TINYGLTF_COMPONENT_TYPE_FLOAT, values.size(), TINYGLTF_TYPE_SCALAR, {}, {});
  auto [lo, hi] = std::minmax_element(values.begin(), values.end());
  return AddAccessor(view, TINYGLTF_COMPONENT_TYPE_FLOAT, values.size(), TINYGLTF_TYPE_SCALAR, {*lo}, {*hi});
}

int BufferBuilder::AddIndices(const std::vector<uint32_t>& indices, long long vertex_count) {
  auto [lo, hi] = std::minmax_element(indices.begin(), indices.end());
  if (vertex_count <= 65536) {
    std::vector<uint16_t> narrow(indices.begin(), indices.end());
    int view = AddView(narrow.data(), narrow.size() * sizeof(uint16_t), TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
    return AddAccessor(view, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, indices.size(), TINYGLTF_TYPE_SCALAR,
                       {double(*lo)}, {double(*hi)});
  }
  int view = AddView(indices.data(), indices.size() * sizeof(uint32_t), TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
  return AddAccessor(view, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, indices.size(), TINYGLTF_TYPE_SCALAR, {double(*lo)},
                     {double(*hi)});
}

int BufferBuilder::AddView(const void* bytes, size_t size, int target) {
  std::vector<unsigned char>& data = model_.buffers[size_t(buffer_)].data;
  data.resize((data.size() + 3) & ~size_t(3), 0);
  tinygltf::BufferView view;
  view.buffer = buffer_;
  view.byteOffset = data.size();
  view.byteLength = size;
  if (target >= 0) view.target = target;
  const unsigned char* p = static_cast<const unsigned char*>(bytes);
  data.insert(data.end(), p, p + size);
  model_.bufferViews.push_back(std::move(view));
  return int(model_.bufferViews.size()) - 1;
}

int BufferBuilder::AddAccessor(int view, int component, size_t count, int type, std::vector<double> lo,
                               std::vector<double> hi) {
  tinygltf::Accessor accessor;
  accessor.bufferView = view;
  accessor.componentType = component;
  accessor.count = count;
  accessor.type = type;
  accessor.minValues = std::move(lo);
  accessor.maxValues = std::move(hi);
  model_.accessors.push_back(std::move(accessor));
  return int(model_.accessors.size()) - 1;
}

uint32_t ReadU32(const std::string& bytes, size_t at) {
  uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = v << 8 | uint8_t(bytes[at + size_t(i)]);
  return v;
}

namespace {

// tinygltf's image writer: an image is written back as it was read. One with a URI (an external
// file, or a data URI of a type tinygltf does not decode) keeps it; one read from a data URI
// (RigImageLoader kept its bytes undecoded) gets the same bytes as a data URI again; one in a
// buffer view is left to tinygltf, which keeps the view.
bool KeepImage(const std::string*, const std::string*, const tinygltf::Image* image, bool, std::string* out_uri,
               void*) {
  if (!image->uri.empty()) {
    *out_uri = image->uri;
    return true;
  }
  if (image->image.empty()) return false;
  std::string mime = image->mimeType.empty() ? std::string("application/octet-stream") : image->mimeType;
  *out_uri = "data:" + mime + ";base64," + Base64(image->image.data(), image->image.size());
  return true;
}

}  // namespace

bool KeepImageBytes(tinygltf::Image* image, const int, std::string*, std::string*, int, int, const unsigned char* bytes,
                    int size, void*) {
  // A buffer view's image stays in its view; a data URI's bytes are kept for KeepImage.
  if (image->bufferView < 0 && bytes && size > 0) image->image.assign(bytes, bytes + size);
  return true;
}

bool WriteModel(const tinygltf::Model& model, bool binary, std::string& bytes, std::string& error) {
  tinygltf::TinyGLTF writer;
  writer.SetImageWriter(&KeepImage, nullptr);
  std::ostringstream out;
  if (!writer.WriteGltfSceneToStream(&model, out, /*prettyPrint=*/!binary, binary) || !out) {
    error = "the glTF library could not write the document";
    return false;
  }
  bytes = out.str();
  // tinygltf 2.7 writes two things glTF forbids, mended here in the JSON it wrote:
  //  - a perspective camera without zfar (an infinite projection) gets zfar 0 (zfar > znear);
  //  - an object with nothing tinygltf knows to write (a node of only unknown members) becomes
  //    null in its array, which readers, tinygltf among them, refuse.
  std::vector<size_t> infinite;
  for (size_t c = 0; c < model.cameras.size(); ++c)
    if (model.cameras[c].type == "perspective" && !(model.cameras[c].perspective.zfar > 0)) infinite.push_back(c);
  const size_t at = binary ? 20 : 0;
  const size_t length = binary ? ReadU32(bytes, 12) : bytes.size();  // The JSON chunk's.
  // Only a document that can need a mend is parsed again: "null" appears in the JSON text of
  // every one with an empty object (and in some others, which are left as they were).
  if (!infinite.empty() || std::string_view(bytes).substr(at, length).find("null") != std::string_view::npos) {
    nlohmann::json doc = nlohmann::json::parse(bytes.substr(at, length));
    bool changed = !infinite.empty();
    for (size_t c : infinite) doc["cameras"][c]["perspective"].erase("zfar");
    for (nlohmann::json& member : doc)
      if (member.is_array())
        for (nlohmann::json& element : member)
          if (element.is_null()) {
            element = nlohmann::json::object();
            changed = true;
          }
    if (changed) {
      std::string text = binary ? doc.dump() : doc.dump(2) + "\n";
      if (binary) {
        text.resize((text.size() + 3) & ~size_t(3), ' ');
        std::string rest = bytes.substr(at + length);
        uint32_t total = uint32_t(20 + text.size() + rest.size()), chunk = uint32_t(text.size());
        bytes = bytes.substr(0, 8);
        for (uint32_t v : {total, chunk})
          for (int k = 0; k < 4; ++k) bytes += char((v >> (8 * k)) & 0xFF);
        bytes += "JSON" + text + rest;
      } else {
        bytes = text;
      }
    }
  }
  if (binary && bytes.size() > std::numeric_limits<uint32_t>::max()) {
    error = "the document is too large for a .glb (4 GiB limit)";
    return false;
  }
  return true;
}

std::string AnimationName(const std::string& source) {
  size_t slash = source.find_last_of("/\\");
  std::string name = slash == std::string::npos ? source : source.substr(slash + 1);
  return name.empty() ? std::string("timeline") : name;
}

}  // namespace mien::runtime::gltf_internal
