// The packed head asset (version 2 holding a version-1 file): it reproduces the ICT OBJ data within float16 precision,
// its parts are what the data README says, and damaged files are refused with a clear message.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include <Eigen/Geometry>

#include "mien/runtime/head.h"
#include "mien/runtime/mesh_io.h"
#include "test_util.h"

namespace mien::runtime {
namespace {

const Head& Builtin() {
  static const Head head = [] {
    std::string error;
    std::optional<Head> h = LoadBuiltinHead(error);
    EXPECT_TRUE(h) << error;
    return h ? std::move(*h) : Head{};
  }();
  return head;
}

TEST(HeadAsset, HalfConversionRoundsToNearestEven) {
  EXPECT_EQ(FloatToHalf(1.0f), 0x3c00);
  EXPECT_EQ(FloatToHalf(-2.0f), 0xc000);
  EXPECT_EQ(FloatToHalf(65504.0f), 0x7bff);
  EXPECT_EQ(FloatToHalf(1e6f), 0x7c00);
  EXPECT_EQ(FloatToHalf(5.9604645e-8f), 0x0001);       // Smallest subnormal.
  EXPECT_EQ(FloatToHalf(1.0f + 1.0f / 2048), 0x3c00);  // Tie -> even.
  EXPECT_EQ(FloatToHalf(1.0f + 3.0f / 2048), 0x3c02);  // Tie -> even (up).
  for (uint32_t h = 0; h < 0x7c00; ++h) EXPECT_EQ(FloatToHalf(HalfToFloat(static_cast<uint16_t>(h))), h);
}

TEST(HeadAsset, BuiltinHeadHasIctCountsAndParts) {
  const Head& head = Builtin();
  ASSERT_EQ(head.mesh.vertices.rows(), 26719);
  EXPECT_EQ(head.mesh.faces.size(), 26384u);
  EXPECT_EQ(head.uvs.rows(), 28911);
  EXPECT_EQ(head.shapes.size(), 41u);
  ASSERT_TRUE(head.FindShape("jawOpen"));
  EXPECT_EQ(head.FindShape("jawOpen")->indices.size(), 14617u);
  // Part sizes (FindHeadParts on ICT's topology and jawOpen); a change here is a change of rule.
  const std::pair<HeadPart, int> expected[] = {
      {HeadPart::Skin, 11248},       {HeadPart::MouthSocket, 2102},  {HeadPart::EyeSocket, 1528},
      {HeadPart::UpperTeeth, 3495},  {HeadPart::LowerTeeth, 3193},   {HeadPart::Tongue, 645},
      {HeadPart::EyeballLeft, 1570}, {HeadPart::EyeballRight, 1570}, {HeadPart::Lashes, 1368}};
  for (auto [part, count] : expected)
    EXPECT_EQ(head.PartVertices(part).size(), static_cast<size_t>(count)) << HeadPartName(part);
  // The subject's left eyeball is on +x.
  double left_x = 0;
  for (int i : head.PartVertices(HeadPart::EyeballLeft)) left_x += head.mesh.vertices(i, 0);
  EXPECT_GT(left_x, 0);
  // Every upper tooth (ICT 17039..19246) is upper, every lower tooth lower.
  for (int i = 17039; i <= 19246; ++i) ASSERT_EQ(head.parts[static_cast<size_t>(i)], HeadPart::UpperTeeth) << i;
  for (int i = 19247; i <= 21450; ++i) ASSERT_EQ(head.parts[static_cast<size_t>(i)], HeadPart::LowerTeeth) << i;
}

TEST(HeadAsset, ReproducesIctObjWithinHalfPrecision) {
  const std::string data = testing::SharedData();
  if (data.empty()) GTEST_SKIP() << "shared data not found (set MIEN_SHARED_DATA)";
  if (!GzipSupported()) GTEST_SKIP() << "built without zlib";
  const Head& head = Builtin();
  SourceManager sources;
  Diagnostics diagnostics(sources);
  const std::string dir = data + "/ict-facekit/";
  std::optional<Mesh> neutral = LoadObj(dir + "generic_neutral_mesh.obj", sources, diagnostics);
  ASSERT_TRUE(neutral) << testing::Text(diagnostics);
  ASSERT_EQ(neutral->vertices.rows(), head.mesh.vertices.rows());
  for (Eigen::Index i = 0; i < neutral->vertices.rows(); ++i)
    for (int k = 0; k < 3; ++k)
      ASSERT_EQ(static_cast<float>(neutral->vertices(i, k)), head.mesh.vertices(i, k)) << i;  // float32 exactly.
  EXPECT_EQ(neutral->faces, head.mesh.faces);

  int shapes = 0;
  double worst = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir + "expressions")) {
    std::string name = entry.path().filename().string();
    name = name.substr(0, name.find('.'));
    const HeadShape* shape = head.FindShape(name);
    ASSERT_TRUE(shape) << name;
    std::optional<Mesh> target = LoadObj(entry.path().string(), sources, diagnostics);
    ASSERT_TRUE(target) << testing::Text(diagnostics);
    ++shapes;
    size_t j = 0;
    for (Eigen::Index i = 0; i < target->vertices.rows(); ++i) {
      const Eigen::RowVector3d d = target->vertices.row(i) - neutral->vertices.row(i);
      if (j < shape->indices.size() && shape->indices[j] == i) {
        // float16 keeps 11 significant bits: each component within 2^-11 of itself (round to
        // nearest), plus 2^-25 where a component is a subnormal half.
        for (int k = 0; k < 3; ++k) {
          const double error = std::abs(shape->deltas(static_cast<Eigen::Index>(j), k) - d(k));
          ASSERT_LE(error, std::ldexp(std::abs(d(k)), -11) + std::ldexp(1.0, -25)) << name << " vertex " << i;
        }
        worst = std::max(worst, (shape->deltas.row(static_cast<Eigen::Index>(j)).cast<double>() - d).norm() / d.norm());
        ++j;
      } else {
        ASSERT_LE(d.norm(), 0.005 + 1e-9) << name << " vertex " << i << " moves but was dropped";
      }
    }
    EXPECT_EQ(j, shape->indices.size()) << name;
  }
  EXPECT_EQ(shapes, 41);
  EXPECT_LE(worst, std::ldexp(1.0, -11));
}

// The builtin bytes, to damage.
std::string AssetBytes() {
  const std::string path = std::string(MIEN_SOURCE_DIR) + "/runtime/head/ict_head.mhead";
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::string Refusal(std::string bytes) {
  std::string error;
  EXPECT_FALSE(ParseHead(bytes, error));
  return error;
}

// The committed asset is the packed form (version 2) of a version-1 file of 2,795,763 bytes.
TEST(HeadAsset, PackedFormHoldsTheVersionOneFileExactly) {
  const std::string packed = AssetBytes();
  std::string error;
  const std::optional<std::string> inner = UnpackHeadBytes(packed, error);
  ASSERT_TRUE(inner) << error;
  EXPECT_EQ(inner->size(), 2795763u);
  EXPECT_LT(packed.size(), 1'600'000u);      // Measured 1,488,887 (zlib 1.2.13); the point is < 2 MB.
  EXPECT_EQ(PackHeadBytes(*inner), packed);  // pack_head's output, byte for byte.
  const std::optional<Head> a = ParseHead(packed, error), b = ParseHead(*inner, error);
  ASSERT_TRUE(a && b) << error;
  EXPECT_EQ(a->mesh.vertices, b->mesh.vertices);
  ASSERT_EQ(a->shapes.size(), b->shapes.size());
  for (size_t s = 0; s < a->shapes.size(); ++s) {
    EXPECT_EQ(a->shapes[s].indices, b->shapes[s].indices) << a->shapes[s].name;
    EXPECT_EQ(a->shapes[s].deltas, b->shapes[s].deltas) << a->shapes[s].name;
  }
  // Any odd or even length survives the planes.
  for (const std::string& bytes : {std::string(), std::string("M"), std::string("MIENHEAD and more")}) {
    std::optional<std::string> back = UnpackHeadBytes(PackHeadBytes(bytes), error);
    ASSERT_TRUE(back) << error;
    EXPECT_EQ(*back, bytes);
  }
}

TEST(HeadAsset, RefusesDamagedFiles) {
  const std::string packed = AssetBytes();
  std::string error;
  const std::string good = UnpackHeadBytes(packed, error).value_or("");
  ASSERT_EQ(good.size(), 2795763u) << error;
  ASSERT_TRUE(ParseHead(good, error)) << error;

  EXPECT_EQ(Refusal(good.substr(0, 10)), "head asset: truncated header");
  std::string bad = good;
  bad[0] = 'X';
  EXPECT_EQ(Refusal(bad), "head asset: not a mien head asset (magic \"MIENHEAD\" missing)");
  bad = good;
  bad[8] = 3;
  EXPECT_EQ(Refusal(bad), "head asset: version 3, this build reads versions 1 and 2");
  bad = good;
  bad[15] = 0x7f;  // Vertex count 2^31 + ...: refused before any allocation.
  EXPECT_EQ(Refusal(bad), "head asset: vertex count 2130733151 out of range");
  EXPECT_EQ(Refusal(good.substr(0, good.size() - 1)),
            "head asset: size 2795762 bytes, the header's counts need 2795763");
  bad = good;
  bad[good.size() / 2] ^= 1;
  EXPECT_EQ(Refusal(bad), "head asset: CRC mismatch (file damaged)");
  EXPECT_EQ(LoadHead("/nonexistent/head.mhead", error), std::nullopt);
  EXPECT_EQ(error, "head asset: cannot open /nonexistent/head.mhead");

  // The packed form: its sizes and CRC before anything is inflated, then the stream itself.
  EXPECT_EQ(Refusal(packed.substr(0, 22)), "head asset: truncated header");
  EXPECT_EQ(Refusal(packed.substr(0, packed.size() - 1)),
            "head asset: size 1488886 bytes, the header's packed size needs 1488887");
  auto with_u32 = [](std::string bytes, size_t at, uint32_t x) {
    for (int k = 0; k < 4; ++k) bytes[at + static_cast<size_t>(k)] = static_cast<char>((x >> (8 * k)) & 0xffu);
    return bytes;
  };
  // Over the bound, or more than deflate can reach from the stream's size: refused unallocated.
  EXPECT_EQ(Refusal(with_u32(packed, 12, (1u << 30) + 1)),
            "head asset: unpacked size 1073741825 bytes is out of range");
  const std::string tiny = PackHeadBytes("MIENHEAD");  // Too short for ParseHead: unpacked directly.
  EXPECT_FALSE(UnpackHeadBytes(with_u32(tiny, 12, 1'000'000), error));
  EXPECT_EQ(error, "head asset: unpacked size 1000000 bytes is out of range");
  bad = packed;
  bad[packed.size() / 2] ^= 1;
  EXPECT_EQ(Refusal(bad), "head asset: CRC mismatch (file damaged)");
  // A size that is a lie within the bound, with the CRC made to match: the stream's end decides.
  auto recrc = [&](std::string bytes) {
    return with_u32(bytes, bytes.size() - 4, Crc32(bytes.data(), bytes.size() - 4));
  };
  EXPECT_EQ(Refusal(recrc(with_u32(packed, 12, 2795764))),
            "head asset: the packed stream does not inflate to exactly 2795764 bytes");
  EXPECT_EQ(Refusal(recrc(with_u32(packed, 12, 2795762))),
            "head asset: the packed stream does not inflate to exactly 2795762 bytes");
  // A packed file inside a packed file is refused, not unpacked again.
  EXPECT_EQ(Refusal(PackHeadBytes(packed)), "head asset: a packed asset must hold a version-1 asset");
}

TEST(HeadAsset, FitRigidRecoversAMotion) {
  Positions from(4, 3);
  from << 0, 0, 0, 1, 0, 0, 0, 2, 0, 0, 0, 3;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Vector3d t(0.5, -1, 2);
  Positions to = (from * R.transpose()).rowwise() + t.transpose();
  RigidMotion m = FitRigid(from, to);
  EXPECT_LT((m.R - R).norm(), 1e-12);
  EXPECT_LT((m.t - t).norm(), 1e-12);
  EXPECT_LT(m.max_residual, 1e-12);
}

}  // namespace
}  // namespace mien::runtime
