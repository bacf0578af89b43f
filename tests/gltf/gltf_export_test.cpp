// glTF export: the document's structure read back from .gltf and .glb bytes.
#include "mien/gltf/gltf_export.h"

#include <cmath>
#include <cstdint>
#include <cstring>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "mien/runtime/default_face.h"
#include "mien/runtime/deform.h"
#include "mien/runtime/forms.h"
#include "gltf_test_util.h"

namespace mien::runtime {
namespace {

using gltf_test::DecodeBase64;
using gltf_test::ReadU32;

using nlohmann::json;

// gltf_test::SmileAndJawTimeline, sampled.
Timeline SmallTimeline() {
  Timeline timeline = gltf_test::SmileAndJawTimeline("small.mien");
  SampleTimeline(timeline);
  return timeline;
}

const DefaultFace& Face() {
  static const DefaultFace face = MakeDefaultFace();
  return face;
}

struct Document {
  json doc;
  std::string bin;
};

Document ExportText(const Timeline& timeline) {
  std::string bytes, error;
  EXPECT_TRUE(ExportGltf(timeline, Face().mesh, Face().model, {}, bytes, error)) << error;
  Document d;
  d.doc = json::parse(bytes);
  std::string uri = d.doc["buffers"][0]["uri"];
  const std::string prefix = "data:application/octet-stream;base64,";
  EXPECT_EQ(uri.compare(0, prefix.size(), prefix), 0);
  d.bin = DecodeBase64(uri.substr(prefix.size()));
  return d;
}

std::vector<float> Floats(const Document& d, int accessor) {
  const json& a = d.doc["accessors"][accessor];
  const json& view = d.doc["bufferViews"][a["bufferView"].get<int>()];
  size_t count = a["count"].get<size_t>() * (a["type"] == "VEC3" ? 3 : 1);
  EXPECT_EQ(a["componentType"], 5126);
  EXPECT_EQ(view["byteLength"].get<size_t>(), count * 4);
  std::vector<float> out(count);
  // byteOffset 0 is the default, which tinygltf leaves out.
  std::memcpy(out.data(), d.bin.data() + view.value("byteOffset", size_t{0}), count * 4);
  return out;
}

TEST(GltfExportTest, MeshTargetsAndNames) {
  Document d = ExportText(SmallTimeline());
  const json& mesh = d.doc["meshes"][0];
  EXPECT_EQ(mesh["extras"]["targetNames"], json({"AU12_L", "AU12_R", "AU26"}));
  EXPECT_EQ(mesh["weights"], json({0.0, 0.0, 0.0}));
  const json& primitive = mesh["primitives"][0];
  ASSERT_EQ(primitive["targets"].size(), 3u);
  const json& position = d.doc["accessors"][primitive["attributes"]["POSITION"].get<int>()];
  EXPECT_EQ(position["count"].get<long>(), Face().mesh.vertices.rows());
  // Fan triangulation: a polygon of n corners gives n - 2 triangles.
  size_t triangles = 0;
  for (const auto& face : Face().mesh.faces) triangles += face.size() - 2;
  EXPECT_EQ(d.doc["accessors"][primitive["indices"].get<int>()]["count"].get<size_t>(), triangles * 3);
  EXPECT_EQ(d.doc["nodes"][0]["name"], "Ann");
  EXPECT_EQ(d.doc["asset"]["version"], "2.0");
}

TEST(GltfExportTest, MinMaxMatchTheStoredFloatsExactly) {
  Document d = ExportText(SmallTimeline());
  const json& primitive = d.doc["meshes"][0]["primitives"][0];
  std::vector<int> accessors = {primitive["attributes"]["POSITION"].get<int>()};
  for (const json& target : primitive["targets"]) accessors.push_back(target["POSITION"].get<int>());
  for (int index : accessors) {
    const json& a = d.doc["accessors"][index];
    ASSERT_TRUE(a.contains("min") && a.contains("max")) << index;
    std::vector<float> v = Floats(d, index);
    for (int c = 0; c < 3; ++c) {
      float lo = v[size_t(c)], hi = v[size_t(c)];
      for (size_t i = size_t(c); i < v.size(); i += 3) lo = std::min(lo, v[i]), hi = std::max(hi, v[i]);
      // The validator compares bounds with the data as float32, so they must be equal, not close.
      EXPECT_EQ(a["min"][c].get<float>(), lo) << index << " " << c;
      EXPECT_EQ(a["max"][c].get<float>(), hi) << index << " " << c;
    }
  }
}

TEST(GltfExportTest, TargetsAreTheUnitFieldsInMetres) {
  Document d = ExportText(SmallTimeline());
  const json& primitive = d.doc["meshes"][0]["primitives"][0];
  const Mesh& mesh = Face().mesh;
  std::vector<float> positions = Floats(d, primitive["attributes"]["POSITION"].get<int>());
  // Default face is in cm: 1 cm = 0.01 m.
  EXPECT_NEAR(positions[0], mesh.vertices(0, 0) * 0.01, 1e-7);
  const AuUnit* unit = Face().model.Find(12, Side::Left);
  ASSERT_NE(unit, nullptr);
  Positions field = UnitField(*unit, mesh.vertices, 1.0);
  std::vector<float> target = Floats(d, primitive["targets"][0]["POSITION"].get<int>());
  double largest = 0;
  for (Eigen::Index i = 0; i < mesh.vertices.rows(); ++i)
    for (int c = 0; c < 3; ++c) {
      // float32 keeps 24 bits: relative 6e-8 of values below 0.1 m.
      EXPECT_NEAR(target[size_t(i) * 3 + c], field(i, c) * 0.01, 1e-8);
      largest = std::max(largest, std::abs(field(i, c)));
    }
  EXPECT_GT(largest, 0.05);  // The smile moves something by more than half a millimetre.
  // The jaw's target is its displacement (sampled deltas, then its screw) at tau = 1.
  Positions jaw = UnitField(*Face().model.Find(26, Side::None), mesh.vertices, 1.0);
  std::vector<float> jaw_target = Floats(d, primitive["targets"][2]["POSITION"].get<int>());
  int chin = mesh.landmarks.at("chin");
  EXPECT_NEAR(jaw_target[size_t(chin) * 3 + 1], jaw(chin, 1) * 0.01, 1e-8);
  EXPECT_LT(jaw(chin, 1), 0);  // Opening moves the chin down.
}

TEST(GltfExportTest, AnimationIsKeyframeMajorAtTheTimelineFps) {
  Timeline timeline = SmallTimeline();
  Document d = ExportText(timeline);
  const json& animation = d.doc["animations"][0];
  EXPECT_EQ(animation["channels"][0]["target"]["path"], "weights");
  EXPECT_EQ(animation["channels"][0]["target"]["node"], 0);
  const json& sampler = animation["samplers"][0];
  EXPECT_EQ(sampler["interpolation"], "LINEAR");
  std::vector<float> times = Floats(d, sampler["input"].get<int>());
  std::vector<float> weights = Floats(d, sampler["output"].get<int>());
  ASSERT_EQ(times.size(), 11u);  // floor(1.0 * 10) + 1 frames.
  ASSERT_EQ(weights.size(), 11u * 3);
  const json& input = d.doc["accessors"][sampler["input"].get<int>()];
  EXPECT_EQ(input["min"][0].get<float>(), 0.0f);
  EXPECT_EQ(input["max"][0].get<float>(), 1.0f);
  for (size_t f = 0; f < times.size(); ++f) {
    EXPECT_FLOAT_EQ(times[f], float(f) / 10.0f);
    for (size_t k = 0; k < 3; ++k)
      EXPECT_FLOAT_EQ(weights[f * 3 + k], float(timeline.tracks[0].channels[k].samples[f])) << f << " " << k;
  }
  // Smoothstep at u = 0.5 is 0.5; the jaw peaks at 0.5 at t = 0.5.
  EXPECT_FLOAT_EQ(weights[5 * 3 + 0], 0.5f);
  EXPECT_FLOAT_EQ(weights[5 * 3 + 2], 0.5f);
}

TEST(GltfExportTest, TheAnimationIsNamedAfterTheScriptNotItsPath) {
  for (const char* source :
       {"small.mien", "/home/someone/secret/small.mien", "C:\\Users\\someone\\small.mien", "../scripts/small.mien"}) {
    Timeline timeline = SmallTimeline();
    timeline.source = source;
    std::string bytes, error;
    ASSERT_TRUE(ExportGltf(timeline, Face().mesh, Face().model, {}, bytes, error)) << error;
    EXPECT_EQ(json::parse(bytes)["animations"][0]["name"], "small.mien") << source;
    EXPECT_EQ(bytes.find("someone"), std::string::npos) << source;
    EXPECT_EQ(bytes.find("scripts"), std::string::npos) << source;
  }
  Timeline unnamed = SmallTimeline();
  unnamed.source.clear();
  std::string bytes, error;
  ASSERT_TRUE(ExportGltf(unnamed, Face().mesh, Face().model, {}, bytes, error)) << error;
  EXPECT_EQ(json::parse(bytes)["animations"][0]["name"], "timeline");
}

TEST(GltfExportTest, UnsampledTimelineExportsTheSameWeights) {
  Timeline sampled = SmallTimeline();
  Timeline raw = sampled;
  for (Channel& channel : raw.tracks[0].channels) channel.samples.clear();
  Document a = ExportText(sampled), b = ExportText(raw);
  EXPECT_EQ(a.bin, b.bin);
}

TEST(GltfExportTest, GlbHeaderChunksAndAlignment) {
  std::string bytes, error;
  GltfOptions options;
  options.binary = true;
  ASSERT_TRUE(ExportGltf(SmallTimeline(), Face().mesh, Face().model, options, bytes, error)) << error;
  ASSERT_GE(bytes.size(), 28u);
  EXPECT_EQ(ReadU32(bytes, 0), 0x46546C67u);
  EXPECT_EQ(ReadU32(bytes, 4), 2u);
  EXPECT_EQ(ReadU32(bytes, 8), bytes.size());
  uint32_t json_length = ReadU32(bytes, 12);
  EXPECT_EQ(ReadU32(bytes, 16), 0x4E4F534Au);
  EXPECT_EQ(json_length % 4, 0u);
  json doc = json::parse(bytes.substr(20, json_length));  // Trailing space padding is whitespace.
  size_t bin_header = 20 + json_length;
  uint32_t bin_length = ReadU32(bytes, bin_header);
  EXPECT_EQ(ReadU32(bytes, bin_header + 4), 0x004E4942u);
  EXPECT_EQ(bin_length % 4, 0u);
  EXPECT_EQ(bin_header + 8 + bin_length, bytes.size());
  EXPECT_FALSE(doc["buffers"][0].contains("uri"));
  size_t byte_length = doc["buffers"][0]["byteLength"].get<size_t>();
  EXPECT_LE(byte_length, bin_length);
  EXPECT_GT(byte_length + 4, bin_length);  // At most 3 bytes of padding.
  for (const json& view : doc["bufferViews"]) EXPECT_EQ(view.value("byteOffset", size_t{0}) % 4, 0u);
  // Same document as the text form apart from the buffer's URI.
  std::string text;
  ASSERT_TRUE(ExportGltf(SmallTimeline(), Face().mesh, Face().model, {}, text, error));
  json text_doc = json::parse(text);
  text_doc["buffers"][0].erase("uri");
  EXPECT_EQ(doc, text_doc);
}

TEST(GltfExportTest, ChannelsWithoutUnitsAreLeftOut) {
  Timeline timeline = SmallTimeline();
  Channel unknown;
  unknown.au = 99;  // No model has an AU99 unit.
  unknown.curves.push_back({0, {{0.0, 0.0}, {1.0, 1.0}}});
  timeline.tracks[0].channels.push_back(unknown);
  SampleTimeline(timeline);
  Document d = ExportText(timeline);
  EXPECT_EQ(d.doc["meshes"][0]["extras"]["targetNames"], json({"AU12_L", "AU12_R", "AU26"}));
}

TEST(GltfExportTest, NoDrivenUnitsGivesAStillMesh) {
  Timeline timeline;
  timeline.tracks.push_back(Track{});
  Document d = ExportText(timeline);
  EXPECT_FALSE(d.doc.contains("animations"));
  EXPECT_FALSE(d.doc["meshes"][0]["primitives"][0].contains("targets"));
}

TEST(GltfExportTest, BadInputIsAnErrorNotACrash) {
  std::string bytes, error;
  GltfOptions options;
  options.track = 1;
  EXPECT_FALSE(ExportGltf(SmallTimeline(), Face().mesh, Face().model, options, bytes, error));
  EXPECT_EQ(error, "glTF export: track 1 does not exist (the timeline has 1 track)");
  EXPECT_TRUE(bytes.empty());

  Mesh empty;
  EXPECT_FALSE(ExportGltf(SmallTimeline(), empty, Face().model, {}, bytes, error));
  EXPECT_EQ(error, "glTF export needs a mesh with vertices and faces");

  Mesh broken = Face().mesh;
  broken.faces.push_back({0, 1, int(broken.vertices.rows())});
  EXPECT_FALSE(ExportGltf(SmallTimeline(), broken, Face().model, {}, bytes, error));
  EXPECT_NE(error.find("refers to vertex"), std::string::npos) << error;

  Mesh nan = Face().mesh;
  nan.vertices(3, 1) = std::nan("");
  EXPECT_FALSE(ExportGltf(SmallTimeline(), nan, Face().model, {}, bytes, error));
  EXPECT_EQ(error, "glTF export: the mesh has non-finite vertex coordinates");

  AuModel mm = Face().model;
  mm.mm_per_unit = 1;
  EXPECT_FALSE(ExportGltf(SmallTimeline(), Face().mesh, mm, {}, bytes, error));
  EXPECT_EQ(error, "glTF export: mesh units (10 mm per unit) differ from the AU model's (1 mm per unit)");
}

}  // namespace
}  // namespace mien::runtime
