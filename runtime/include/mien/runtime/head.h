// The project's default head: the ICT-FaceKit neutral mesh and its 41 expression shapes, packed
// into one binary asset (runtime/head/README.md documents the layout), and its named parts.
#pragma once

#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "mien/runtime/au_model.h"
#include "mien/runtime/mesh.h"

namespace mien::runtime {

// Asset layout constants (runtime/head/README.md, "File layout").
constexpr char kHeadMagic[8] = {'M', 'I', 'E', 'N', 'H', 'E', 'A', 'D'};
constexpr uint32_t kHeadFormatVersion = 1;
constexpr size_t kHeadHeaderBytes = 48;
// Version 2, the form the built-in head is stored in: a version-1 file whose bytes are split into
// even and odd planes and deflated, behind a 20-byte header (magic, version, unpacked size, packed
// size) and a CRC-32 (runtime/head/README.md, "Packed form").
constexpr uint32_t kHeadPackedVersion = 2;
constexpr size_t kHeadPackedHeaderBytes = 20;
// The largest version-1 file a version-2 file may unpack to (the bound LoadHead puts on files).
constexpr uint32_t kHeadMaxUnpackedBytes = 1u << 30;
// Limits checked against the header before anything is allocated.
constexpr uint32_t kHeadMaxVertices = 5'000'000;
constexpr uint32_t kHeadMaxShapes = 1024;
constexpr uint32_t kHeadMaxNameBytes = 255;

// IEEE 754 binary16 from a float, rounding to nearest even (overflow gives infinity, NaN stays NaN).
inline uint16_t FloatToHalf(float value) {
  uint32_t f;
  std::memcpy(&f, &value, 4);
  const uint32_t sign = (f >> 16) & 0x8000u;
  const uint32_t abs = f & 0x7fffffffu;
  if (abs >= 0x7f800000u) return static_cast<uint16_t>(sign | 0x7c00u | (abs > 0x7f800000u ? 0x200u : 0u));
  if (abs >= 0x477ff000u) return static_cast<uint16_t>(sign | 0x7c00u);  // Rounds to >= 65520: infinity.
  if (abs < 0x38800000u) {                                               // Half subnormal or zero.
    if (abs < 0x33000000u) return static_cast<uint16_t>(sign);           // Below half the smallest subnormal.
    const uint32_t mant = (abs & 0x007fffffu) | 0x00800000u;
    // value = mant * 2^(e - 150) and the half subnormal unit is 2^-24, so bits = mant >> (126 - e).
    const int s = 126 - static_cast<int>(abs >> 23);  // 14..24.
    uint32_t h = mant >> s;
    const uint32_t rest = mant & ((1u << s) - 1), half = 1u << (s - 1);
    if (rest > half || (rest == half && (h & 1u))) ++h;
    return static_cast<uint16_t>(sign | h);
  }
  uint32_t h = ((abs - 0x38000000u) >> 13);  // Rebias exponent 127 -> 15, keep 10 mantissa bits.
  const uint32_t rest = abs & 0x1fffu;
  if (rest > 0x1000u || (rest == 0x1000u && (h & 1u))) ++h;  // Carry may round up into the exponent.
  return static_cast<uint16_t>(sign | h);
}

// The float that binary16 `bits` encodes (exact: every half is a float).
inline float HalfToFloat(uint16_t bits) {
  const uint32_t sign = static_cast<uint32_t>(bits & 0x8000u) << 16;
  const uint32_t exp = (bits >> 10) & 0x1fu, mant = bits & 0x3ffu;
  uint32_t f;
  if (exp == 0x1f) {
    f = sign | 0x7f800000u | (mant << 13);
  } else if (exp != 0) {
    f = sign | ((exp + 112u) << 23) | (mant << 13);
  } else {
    float v = static_cast<float>(mant) * (1.0f / 16777216.0f);  // mant * 2^-24.
    return sign ? -v : v;
  }
  float out;
  std::memcpy(&out, &f, 4);
  return out;
}

// CRC-32 (IEEE 802.3, the zlib/PNG polynomial) of `size` bytes, continuing from `crc` (0 to start).
inline uint32_t Crc32(const void* data, size_t size, uint32_t crc = 0) {
  static const auto table = [] {
    struct Table {
      uint32_t entry[256];
    } t{};
    for (uint32_t i = 0; i < 256; ++i) {
      uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xedb88320u ^ (c >> 1) : c >> 1;
      t.entry[i] = c;
    }
    return t;
  }();
  const unsigned char* p = static_cast<const unsigned char*>(data);
  crc = ~crc;
  for (size_t i = 0; i < size; ++i) crc = table.entry[(crc ^ p[i]) & 0xffu] ^ (crc >> 8);
  return ~crc;
}

// One expression shape as the asset stores it: the vertices that move more than the packer's
// threshold and their displacement (shape - neutral) at weight 1.
struct HeadShape {
  std::string name;                                                 // ICT name, e.g. "jawOpen", "mouthSmile_L".
  std::vector<int> indices;                                         // #K strictly increasing vertex indices.
  Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor> deltas;  // #K by 3, model units.
};

// A named part of the head; every vertex belongs to exactly one.
enum class HeadPart : uint8_t {
  Skin,         // Face, head and neck (ICT 0..11247).
  MouthSocket,  // Inside of the mouth (11248..13293).
  EyeSocket,    // Eye sockets, lacrimal fluid, eye blend and occlusion meshes (13294..14061, 24591..25350).
  UpperTeeth,   // Upper teeth and upper gums (move with the skull).
  LowerTeeth,   // Lower teeth and lower gums (move with the jaw).
  Tongue,
  EyeballLeft,  // Sclera and iris on the subject's left (+x).
  EyeballRight,
  Lashes,
};
constexpr int kHeadPartCount = 9;

// Lower-case name of `part` ("skin", "eyeball_l", "upper_teeth", ...).
const char* HeadPartName(HeadPart part);

// The unpacked asset.
struct Head {
  Mesh mesh;                                                     // Neutral positions (cm) and polygons, landmarks.
  Eigen::Matrix<float, Eigen::Dynamic, 2, Eigen::RowMajor> uvs;  // #T by 2 texture coordinates.
  std::vector<std::vector<int>> face_uvs;                        // Per face, one index into `uvs` per corner.
  std::vector<HeadShape> shapes;                                 // In the asset's order (sorted by name).
  std::vector<HeadPart> parts;                                   // #V, the part of each vertex.

  // The shape called `name`, or nullptr.
  const HeadShape* FindShape(const std::string& name) const;
  // Indices of the vertices of `part`, increasing.
  std::vector<int> PartVertices(HeadPart part) const;
};

// Decodes an asset from its bytes, either version. Checks the magic, version, every count against
// the limits and the byte size (before allocating), the CRC, index ranges and order; on failure
// returns nullopt with `error` saying what is wrong ("head asset: ...").
std::optional<Head> ParseHead(const std::string& bytes, std::string& error);

// A version-1 file's bytes as the version-2 (packed) file holding them; depends only on the bytes
// and zlib's level-9 output.
std::string PackHeadBytes(const std::string& v1);

// The version-1 file inside a version-2 file, or nullopt with `error`: the sizes, the unpacked
// size's bound and the CRC are checked before anything is inflated, and the stream must inflate
// to exactly the size it claims.
std::optional<std::string> UnpackHeadBytes(const std::string& v2, std::string& error);

// Reads the file at `path` and parses it; a missing or unreadable file is an error too.
std::optional<Head> LoadHead(const std::string& path, std::string& error);

// The asset compiled into the library (runtime/head/ict_head.mhead), parsed once per call.
std::optional<Head> LoadBuiltinHead(std::string& error);

// A rigid motion x -> R x + t and how far the points it was fitted to are from it.
struct RigidMotion {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  // Proper rotation (det +1).
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  double max_residual = 0;  // Largest |R from_i + t - to_i|, model units.
};

// Least-squares rigid motion taking `from` to `to` (both #N by 3, N >= 3; Kabsch's SVD method).
RigidMotion FitRigid(const Positions& from, const Positions& to);

// Assigns every vertex a part from the connected components of the faces and the ICT vertex
// ranges (data README). ICT's gums and tongue are one connected mesh; `jaw_open` (the jawOpen
// shape) splits it: vertices that stay put are the upper gums, those moving with the lower teeth
// (within 0.2 mm of their best rigid motion) are the lower gums when within 4 mm of a lower tooth
// and the tongue otherwise, and the few where the mesh meets the throat (neither) go with the
// mouth socket. Requires the ICT topology (26,719 vertices); returns false with `error` otherwise.
bool FindHeadParts(const Mesh& mesh, const HeadShape& jaw_open, std::vector<HeadPart>& parts, std::string& error);

// The AU -> shape table compiled into the library (runtime/head/au_shapes.csv).
std::string BuiltinAuShapeTable();

// Centre of the least-squares sphere through the vertices of `eyeball` (EyeballLeft or Right).
Eigen::Vector3d EyeballCentre(const Head& head, HeadPart eyeball);

// The head's AU model (docs/default-face.md): for each (au, side) of `au_table_csv` (the format
// of au_shapes.csv), a sampled unit whose displacement is the weighted sum of its shapes; where
// that moves the lower teeth, their best rigid motion becomes the unit's screw (lower teeth,
// gums and tongue follow it exactly, the skin by its share of it, the rest as residual
// displacement, exact at intensity 1); upper teeth and eyeballs never move with a shape. Adds
// authored units: AU61-64 turn each eyeball about its centre (sampled screws, sides L and R),
// AU51-58 turn head and neck (form (2)) with a falloff to zero at the neck base. Returns nullopt
// with `error` for a malformed table or a shape the head lacks.
std::optional<AuModel> MakeHeadModel(const Head& head, const std::string& au_table_csv, std::string& error);

}  // namespace mien::runtime
