#include "mien/runtime/head.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <numeric>

#include <Eigen/LU>
#include <Eigen/SVD>

namespace mien::runtime {
namespace {

// Little-endian reads from a byte string whose size was checked beforehand.
struct Cursor {
  const unsigned char* p;
  uint32_t U32() {
    uint32_t x = static_cast<uint32_t>(p[0]) | static_cast<uint32_t>(p[1]) << 8 | static_cast<uint32_t>(p[2]) << 16 |
                 static_cast<uint32_t>(p[3]) << 24;
    p += 4;
    return x;
  }
  uint16_t U16() {
    uint16_t x = static_cast<uint16_t>(p[0] | p[1] << 8);
    p += 2;
    return x;
  }
  float F32() {
    uint32_t bits = U32();
    float f;
    std::memcpy(&f, &bits, 4);
    return f;
  }
  uint32_t Index(uint32_t width) { return width == 2 ? U16() : U32(); }
};

// ICT vertex ranges (data README / README.upstream.md), inclusive.
struct Range {
  int first, last;
};
constexpr int kIctVertices = 26719;
constexpr Range kSkin{0, 11247}, kMouth{11248, 13293}, kEyeSocket{13294, 14061}, kGums{14062, 17038},
    kUpperTeeth{17039, 19246}, kLowerTeeth{19247, 21450}, kEyeballA{21451, 23020}, kEyeballB{23021, 24590},
    kEyeExtras{24591, 25350}, kLashes{25351, 26718};

int Find(std::vector<int>& parent, int x) {
  while (parent[static_cast<size_t>(x)] != x) {
    parent[static_cast<size_t>(x)] = parent[static_cast<size_t>(parent[static_cast<size_t>(x)])];
    x = parent[static_cast<size_t>(x)];
  }
  return x;
}

}  // namespace

const char* HeadPartName(HeadPart part) {
  switch (part) {
    case HeadPart::Skin: return "skin";
    case HeadPart::MouthSocket: return "mouth_socket";
    case HeadPart::EyeSocket: return "eye_socket";
    case HeadPart::UpperTeeth: return "upper_teeth";
    case HeadPart::LowerTeeth: return "lower_teeth";
    case HeadPart::Tongue: return "tongue";
    case HeadPart::EyeballLeft: return "eyeball_l";
    case HeadPart::EyeballRight: return "eyeball_r";
    case HeadPart::Lashes: return "lashes";
  }
  return "?";
}

const HeadShape* Head::FindShape(const std::string& name) const {
  for (const HeadShape& s : shapes)
    if (s.name == name) return &s;
  return nullptr;
}

std::vector<int> Head::PartVertices(HeadPart part) const {
  std::vector<int> out;
  for (size_t i = 0; i < parts.size(); ++i)
    if (parts[i] == part) out.push_back(static_cast<int>(i));
  return out;
}

std::optional<Head> ParseHead(const std::string& bytes, std::string& error) {
  auto fail = [&](const std::string& what) -> std::optional<Head> {
    error = "head asset: " + what;
    return std::nullopt;
  };
  if (bytes.size() < kHeadHeaderBytes + 4) return fail("truncated header");
  if (std::memcmp(bytes.data(), kHeadMagic, 8) != 0) return fail("not a mien head asset (magic \"MIENHEAD\" missing)");
  Cursor c{reinterpret_cast<const unsigned char*>(bytes.data()) + 8};
  const uint32_t version = c.U32();
  if (version == kHeadPackedVersion) {
    std::optional<std::string> inner = UnpackHeadBytes(bytes, error);
    if (!inner) return std::nullopt;
    // The packed form holds a version-1 file, never another packed one.
    if (inner->size() >= 12 &&
        Cursor{reinterpret_cast<const unsigned char*>(inner->data()) + 8}.U32() != kHeadFormatVersion)
      return fail("a packed asset must hold a version-1 asset");
    return ParseHead(*inner, error);
  }
  if (version != kHeadFormatVersion)
    return fail("version " + std::to_string(version) + ", this build reads versions 1 and 2");
  const uint32_t V = c.U32(), T = c.U32(), F = c.U32(), C = c.U32(), S = c.U32(), K = c.U32(), N = c.U32(),
                 width = c.U32();
  const float mm_per_unit = c.F32();
  if (V == 0 || V > kHeadMaxVertices) return fail("vertex count " + std::to_string(V) + " out of range");
  if (T > kHeadMaxVertices || F > 2 * kHeadMaxVertices || C > 8ull * kHeadMaxVertices)
    return fail("texture coordinate, face or corner count out of range");
  if (S > kHeadMaxShapes || N > S * kHeadMaxNameBytes) return fail("shape count or name bytes out of range");
  if (static_cast<uint64_t>(K) > static_cast<uint64_t>(S) * V) return fail("more shape entries than shapes x vertices");
  if (width != 2 && width != 4) return fail("index width must be 2 or 4");
  if (width == 2 && (V > 65536 || T > 65536)) return fail("16-bit indices for more than 65,536 vertices");
  if (!(mm_per_unit > 0) || !std::isfinite(mm_per_unit)) return fail("mm_per_unit must be positive");
  // Every count is bounded above, so this sum cannot overflow 64 bits.
  const uint64_t expected = kHeadHeaderBytes + 8ull * S + N + 12ull * V + 8ull * T + F + 2ull * width * C +
                            static_cast<uint64_t>(width) * K + 6ull * K + 4;
  if (expected != bytes.size())
    return fail("size " + std::to_string(bytes.size()) + " bytes, the header's counts need " +
                std::to_string(expected));
  Cursor tail{reinterpret_cast<const unsigned char*>(bytes.data()) + bytes.size() - 4};
  if (Crc32(bytes.data(), bytes.size() - 4) != tail.U32()) return fail("CRC mismatch (file damaged)");

  Head head;
  std::vector<uint32_t> counts(S), name_lengths(S);
  uint64_t count_sum = 0, name_sum = 0;
  for (uint32_t s = 0; s < S; ++s) {
    counts[s] = c.U32();
    name_lengths[s] = c.U32();
    count_sum += counts[s];
    name_sum += name_lengths[s];
    if (counts[s] > V) return fail("shape " + std::to_string(s) + " lists more vertices than the mesh has");
    if (name_lengths[s] == 0 || name_lengths[s] > kHeadMaxNameBytes) return fail("shape name length out of range");
  }
  if (count_sum != K || name_sum != N) return fail("shape table does not add up to the header's totals");
  head.shapes.resize(S);
  for (uint32_t s = 0; s < S; ++s) {
    head.shapes[s].name.assign(reinterpret_cast<const char*>(c.p), name_lengths[s]);
    c.p += name_lengths[s];
  }
  Mesh& mesh = head.mesh;
  mesh.units = "cm";
  mesh.mm_per_unit = mm_per_unit;
  mesh.vertices.resize(V, 3);
  for (uint32_t i = 0; i < V; ++i)
    for (int k = 0; k < 3; ++k) {
      float x = c.F32();
      if (!std::isfinite(x)) return fail("vertex " + std::to_string(i) + " is not finite");
      mesh.vertices(i, k) = x;
    }
  head.uvs.resize(T, 2);
  for (uint32_t i = 0; i < T; ++i)
    for (int k = 0; k < 2; ++k) head.uvs(i, k) = c.F32();
  std::vector<int> sizes(F);
  uint64_t corner_sum = 0;
  for (uint32_t f = 0; f < F; ++f) {
    sizes[f] = *c.p++;
    if (sizes[f] < 3) return fail("face " + std::to_string(f) + " has fewer than 3 corners");
    corner_sum += static_cast<uint64_t>(sizes[f]);
  }
  if (corner_sum != C) return fail("face sizes do not add up to the corner count");
  mesh.faces.resize(F);
  head.face_uvs.resize(F);
  for (uint32_t f = 0; f < F; ++f) {
    mesh.faces[f].resize(static_cast<size_t>(sizes[f]));
    for (int& v : mesh.faces[f]) {
      v = static_cast<int>(c.Index(width));
      if (static_cast<uint32_t>(v) >= V) return fail("face " + std::to_string(f) + " names a vertex out of range");
    }
  }
  for (uint32_t f = 0; f < F; ++f) {
    head.face_uvs[f].resize(static_cast<size_t>(sizes[f]));
    for (int& t : head.face_uvs[f]) {
      t = static_cast<int>(c.Index(width));
      if (static_cast<uint32_t>(t) >= T)
        return fail("face " + std::to_string(f) + " names a texture coordinate out of range");
    }
  }
  for (uint32_t s = 0; s < S; ++s) {
    HeadShape& shape = head.shapes[s];
    shape.indices.resize(counts[s]);
    for (uint32_t j = 0; j < counts[s]; ++j) {
      uint32_t v = c.Index(width);
      if (v >= V || (j > 0 && v <= static_cast<uint32_t>(shape.indices[j - 1])))
        return fail("shape " + shape.name + ": vertex indices not increasing or out of range");
      shape.indices[j] = static_cast<int>(v);
    }
  }
  for (uint32_t s = 0; s < S; ++s) {
    HeadShape& shape = head.shapes[s];
    shape.deltas.resize(counts[s], 3);
    for (uint32_t j = 0; j < counts[s]; ++j)
      for (int k = 0; k < 3; ++k) {
        float d = HalfToFloat(c.U16());
        if (!std::isfinite(d)) return fail("shape " + shape.name + ": delta not finite");
        shape.deltas(j, k) = d;
      }
  }
  if (V == static_cast<uint32_t>(kIctVertices)) {
    const HeadShape* jaw = head.FindShape("jawOpen");
    if (!jaw) return fail("no jawOpen shape to tell the jaw's parts apart");
    if (!FindHeadParts(mesh, *jaw, head.parts, error)) return std::nullopt;
    // Named vertices from ICT's Multi-PIE 68-point landmark list (README.upstream.md, points 8,
    // 30, 36, 39, 42, 45, 48, 54, 62, 66).
    mesh.landmarks = {{"chin", 966},
                      {"nose_tip", 4857},
                      {"eye_outer_r", 1507},
                      {"eye_inner_r", 1528},
                      {"eye_inner_l", 3742},
                      {"eye_outer_l", 3721},
                      {"mouth_corner_r", 5708},
                      {"mouth_corner_l", 6213},
                      {"upper_lip_inner", 5533},
                      {"lower_lip_inner", 5517}};
  } else {
    head.parts.assign(V, HeadPart::Skin);
  }
  return head;
}

std::optional<Head> LoadHead(const std::string& path, std::string& error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    error = "head asset: cannot open " + path;
    return std::nullopt;
  }
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  // An asset of the largest allowed counts is far below 1 GB; refuse anything bigger unread.
  if (size < 0 || size > (std::streamoff{1} << 30)) {
    error = "head asset: " + path + " is not a regular file below 1 GB";
    return std::nullopt;
  }
  in.seekg(0);
  std::string bytes(static_cast<size_t>(size), '\0');
  if (!in.read(bytes.data(), size)) {
    error = "head asset: cannot read " + path;
    return std::nullopt;
  }
  return ParseHead(bytes, error);
}

RigidMotion FitRigid(const Positions& from, const Positions& to) {
  RigidMotion m;
  const Eigen::RowVector3d a = from.colwise().mean(), b = to.colwise().mean();
  const Eigen::Matrix3d H = (from.rowwise() - a).transpose() * (to.rowwise() - b);
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d fix = Eigen::Matrix3d::Identity();
  if ((svd.matrixV() * svd.matrixU().transpose()).determinant() < 0) fix(2, 2) = -1;  // No reflection.
  m.R = svd.matrixV() * fix * svd.matrixU().transpose();
  m.t = b.transpose() - m.R * a.transpose();
  for (Eigen::Index i = 0; i < from.rows(); ++i)
    m.max_residual = std::max(m.max_residual, (m.R * from.row(i).transpose() + m.t - to.row(i).transpose()).norm());
  return m;
}

bool FindHeadParts(const Mesh& mesh, const HeadShape& jaw_open, std::vector<HeadPart>& parts, std::string& error) {
  const int V = static_cast<int>(mesh.vertices.rows());
  if (V != kIctVertices) {
    error = "head parts: expected the ICT topology (26,719 vertices), got " + std::to_string(V);
    return false;
  }
  std::vector<int> parent(static_cast<size_t>(V));
  std::iota(parent.begin(), parent.end(), 0);
  for (const std::vector<int>& face : mesh.faces)
    for (size_t k = 1; k < face.size(); ++k) {
      int a = Find(parent, face[0]), b = Find(parent, face[k]);
      if (a != b) parent[static_cast<size_t>(std::max(a, b))] = std::min(a, b);
    }
  std::vector<int> component(static_cast<size_t>(V));
  for (int i = 0; i < V; ++i) component[static_cast<size_t>(i)] = Find(parent, i);

  // A README range is a set of whole components: a component crossing a range boundary means the
  // topology is not ICT's and the ranges cannot be trusted.
  // (ICT's skin, mouth socket and eye sockets are one connected surface, so they are one group.)
  const Range ranges[] = {kSkin,       kMouth,    kEyeSocket, kGums,      kUpperTeeth,
                          kLowerTeeth, kEyeballA, kEyeballB,  kEyeExtras, kLashes};
  const int group[] = {0, 0, 0, 1, 2, 3, 4, 5, 6, 7};
  std::vector<int> range_of(static_cast<size_t>(V), -1);
  for (int r = 0; r < static_cast<int>(std::size(ranges)); ++r)
    for (int i = ranges[r].first; i <= ranges[r].last; ++i) range_of[static_cast<size_t>(i)] = group[r];
  std::vector<int> component_range(static_cast<size_t>(V), -2);
  for (int i = 0; i < V; ++i) {
    int& cr = component_range[static_cast<size_t>(component[static_cast<size_t>(i)])];
    const int r = range_of[static_cast<size_t>(i)];
    if (cr == -2) cr = r;
    else if (cr != r) {
      error = "head parts: vertex " + std::to_string(i) + " is connected across the ICT part ranges";
      return false;
    }
  }

  parts.assign(static_cast<size_t>(V), HeadPart::Skin);
  auto set = [&](Range r, HeadPart p) {
    for (int i = r.first; i <= r.last; ++i) parts[static_cast<size_t>(i)] = p;
  };
  set(kSkin, HeadPart::Skin);
  set(kMouth, HeadPart::MouthSocket);
  set(kEyeSocket, HeadPart::EyeSocket);
  set(kEyeExtras, HeadPart::EyeSocket);
  set(kUpperTeeth, HeadPart::UpperTeeth);
  set(kLowerTeeth, HeadPart::LowerTeeth);
  set(kLashes, HeadPart::Lashes);
  // The two eyeballs: the one whose centre has the larger x is the subject's left.
  auto mean_x = [&](Range r) { return mesh.vertices.col(0).segment(r.first, r.last - r.first + 1).mean(); };
  const bool a_left = mean_x(kEyeballA) > mean_x(kEyeballB);
  set(kEyeballA, a_left ? HeadPart::EyeballLeft : HeadPart::EyeballRight);
  set(kEyeballB, a_left ? HeadPart::EyeballRight : HeadPart::EyeballLeft);

  // Gums and tongue, by how jawOpen moves them relative to the lower teeth's rigid motion.
  Positions d = Positions::Zero(V, 3);
  for (size_t j = 0; j < jaw_open.indices.size(); ++j)
    d.row(jaw_open.indices[j]) = jaw_open.deltas.row(static_cast<Eigen::Index>(j)).cast<double>();
  const int teeth = kLowerTeeth.last - kLowerTeeth.first + 1;
  const Positions from = mesh.vertices.middleRows(kLowerTeeth.first, teeth);
  const Positions to = from + d.middleRows(kLowerTeeth.first, teeth);
  const RigidMotion jaw = FitRigid(from, to);
  constexpr double kStill = 0.01, kWithJaw = 0.02, kGumReach = 0.4;  // cm.
  for (int i = kGums.first; i <= kGums.last; ++i) {
    const Eigen::Vector3d v = mesh.vertices.row(i).transpose();
    const Eigen::Vector3d off_jaw = jaw.R * v + jaw.t - v - d.row(i).transpose();
    HeadPart& p = parts[static_cast<size_t>(i)];
    if (d.row(i).norm() < kStill) {
      p = HeadPart::UpperTeeth;
    } else if (off_jaw.norm() < kWithJaw) {
      double nearest = (from.rowwise() - v.transpose()).rowwise().squaredNorm().minCoeff();
      p = nearest < kGumReach * kGumReach ? HeadPart::LowerTeeth : HeadPart::Tongue;
    } else {
      p = HeadPart::MouthSocket;
    }
  }
  return true;
}

}  // namespace mien::runtime
