// Helpers shared by the face export and the rig export over tinygltf's Model: data appended to
// one buffer with its views and accessors, and the document written as .gltf or .glb bytes.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <tiny_gltf.h>

namespace mien::runtime::gltf_internal {

// Appends accessors, each with its own buffer view, to buffer `buffer` of `model` (created when
// the model has none); every view starts on a 4-byte boundary so float and uint32 data are aligned.
class BufferBuilder {
 public:
  BufferBuilder(tinygltf::Model& model, int buffer);

  // Float VEC3 data (#n by 3, row-major) with its exact float min/max; `target` is the view's
  // target (34962, or -1 for none). Returns the accessor index.
  int AddVec3(const std::vector<float>& xyz, int target);
  // Float VEC4 data (#n by 4, row-major: quaternions x, y, z, w), without bounds.
  int AddVec4(const std::vector<float>& xyzw);
  // Float SCALAR data; `with_bounds` adds min/max (required on animation inputs).
  int AddScalars(const std::vector<float>& values, bool with_bounds);
  // Triangle indices in the narrowest type that holds `vertex_count - 1`.
  int AddIndices(const std::vector<uint32_t>& indices, long long vertex_count);

 private:
  int AddView(const void* bytes, size_t size, int target);
  int AddAccessor(int view, int component, size_t count, int type, std::vector<double> lo, std::vector<double> hi);

  tinygltf::Model& model_;
  int buffer_;
};

// The little-endian uint32 at byte `at` of `bytes` (a GLB header or chunk field); at + 4 must be
// at most bytes.size().
uint32_t ReadU32(const std::string& bytes, size_t at);

// tinygltf's image loader for reading a rig: nothing is decoded; an image read from a data URI
// keeps its bytes (written back as they were), one in a buffer view stays there.
bool KeepImageBytes(tinygltf::Image* image, const int index, std::string* error, std::string* warning, int width,
                    int height, const unsigned char* bytes, int size, void* user);

// The document as .glb (binary: buffer 0 in the BIN chunk) or pretty-printed .gltf text with
// every buffer embedded as a base64 data URI; images are written back as they were read. False with `error` set when
// tinygltf fails.
bool WriteModel(const tinygltf::Model& model, bool binary, std::string& bytes, std::string& error);

// The file name of `source` without its folders ('/' or '\\' separated): the animation's name,
// so that no path of the machine that compiled the script reaches the asset; "timeline" if empty.
std::string AnimationName(const std::string& source);

}  // namespace mien::runtime::gltf_internal
