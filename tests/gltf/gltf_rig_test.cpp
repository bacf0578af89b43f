// The rig export (mien/gltf/gltf_rig.h) on rigs the test builds as glTF JSON: the new animation's
// weights and head rotation against the timeline, the rest of the file unchanged, name matching,
// and every refusal a clean message.
#include "mien/gltf/gltf_rig.h"

#include "mien/base/base64.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <unistd.h>

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "gltf_test_util.h"

// Its own namespace: the unity build compiles it with gltf_export_test.cpp, whose helpers share names.
namespace mien::runtime::rig_tests {
namespace {

using gltf_test::DecodeBase64;
using nlohmann::json;

void AppendFloats(std::string& bin, const std::vector<float>& values) {
  bin.append(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(float));
}

// A rig as an exporter writes one: a triangle mesh "Face" with the morph targets `names` (each
// moving one vertex), named in mesh.extras.targetNames, with rest weights 0 except the last
// (0.25); nodes Armature (turned 90 degrees about Y) > Neck > Head (a rest rotation of its own),
// the Face node beside them; a material with an extension, an animation "Idle" of the Neck, a
// skin, and asset extras; one buffer as a data URI.
json MakeRig(const std::vector<std::string>& names) {
  std::string bin;
  AppendFloats(bin, {0, 0, 0, 1, 0, 0, 0, 1, 0});  // POSITION
  for (size_t k = 0; k < names.size(); ++k) AppendFloats(bin, {0, 0, 0.01f * float(k + 1), 0, 0, 0, 0, 0, 0});
  const size_t idle_at = bin.size();
  AppendFloats(bin, {0, 1});
  AppendFloats(bin, {0, 0, 0, 1, 0, 0.0998f, 0, 0.995f});
  const size_t ibm_at = bin.size();
  for (int j = 0; j < 2; ++j) AppendFloats(bin, {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1});
  json doc;
  doc["asset"] = {{"version", "2.0"}, {"generator", "mien rig test"}, {"extras", {{"author", "test"}}}};
  doc["extensionsUsed"] = {"KHR_materials_emissive_strength"};
  doc["scene"] = 0;
  doc["scenes"] = {{{"nodes", {0, 3}}}};
  const double s = std::sqrt(0.5);
  doc["nodes"] = {{{"name", "Armature"}, {"rotation", {0, s, 0, s}}, {"children", {1}}},
                  {{"name", "Neck"}, {"translation", {0, 1.5, 0}}, {"children", {2}}},
                  {{"name", "Head"}, {"translation", {0, 0.1, 0}}, {"rotation", {0.0998, 0, 0, 0.995}}},
                  {{"name", "Face"}, {"mesh", 0}, {"skin", 0}}};
  json targets = json::array();
  for (size_t k = 0; k < names.size(); ++k) targets.push_back({{"POSITION", int(k + 1)}});
  std::vector<double> weights(names.size(), 0.0);
  if (!weights.empty()) weights.back() = 0.25;
  json primitive = {{"attributes", {{"POSITION", 0}}}, {"material", 0}};
  if (!names.empty()) primitive["targets"] = targets;
  json mesh = {{"name", "Face"}, {"primitives", json::array({primitive})}};
  if (!names.empty()) {
    mesh["weights"] = weights;
    mesh["extras"] = {{"targetNames", names}};
  }
  // json::array, not {mesh}: a braced list of one json is a copy for clang and an array for gcc.
  doc["meshes"] = json::array({mesh});
  doc["materials"] = {{{"name", "Skin"},
                       {"pbrMetallicRoughness", {{"baseColorFactor", {0.8, 0.6, 0.5, 1.0}}}},
                       {"extensions", {{"KHR_materials_emissive_strength", {{"emissiveStrength", 2.0}}}}}}};
  json accessors = json::array();
  json views = json::array();
  views.push_back({{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 36}});
  accessors.push_back({{"bufferView", 0},
                       {"componentType", 5126},
                       {"count", 3},
                       {"type", "VEC3"},
                       {"min", {0, 0, 0}},
                       {"max", {1, 1, 0}}});
  for (size_t k = 0; k < names.size(); ++k) {
    views.push_back({{"buffer", 0}, {"byteOffset", 36 * (k + 1)}, {"byteLength", 36}});
    accessors.push_back({{"bufferView", k + 1},
                         {"componentType", 5126},
                         {"count", 3},
                         {"type", "VEC3"},
                         {"min", {0, 0, 0}},
                         {"max", {0, 0, 0.01 * double(k + 1)}}});
  }
  const size_t v = views.size();
  views.push_back({{"buffer", 0}, {"byteOffset", idle_at}, {"byteLength", 8}});
  views.push_back({{"buffer", 0}, {"byteOffset", idle_at + 8}, {"byteLength", 32}});
  views.push_back({{"buffer", 0}, {"byteOffset", ibm_at}, {"byteLength", 128}});
  const size_t a = accessors.size();
  accessors.push_back(
      {{"bufferView", v}, {"componentType", 5126}, {"count", 2}, {"type", "SCALAR"}, {"min", {0}}, {"max", {1}}});
  accessors.push_back({{"bufferView", v + 1}, {"componentType", 5126}, {"count", 2}, {"type", "VEC4"}});
  accessors.push_back({{"bufferView", v + 2}, {"componentType", 5126}, {"count", 2}, {"type", "MAT4"}});
  doc["accessors"] = accessors;
  doc["bufferViews"] = views;
  doc["skins"] = {{{"name", "Armature"}, {"joints", {1, 2}}, {"inverseBindMatrices", a + 2}}};
  doc["animations"] = {{{"name", "Idle"},
                        {"samplers", {{{"input", a}, {"output", a + 1}, {"interpolation", "LINEAR"}}}},
                        {"channels", {{{"sampler", 0}, {"target", {{"node", 1}, {"path", "rotation"}}}}}}}};
  doc["buffers"] = {
      {{"byteLength", bin.size()}, {"uri", "data:application/octet-stream;base64," + Base64(bin.data(), bin.size())}}};
  return doc;
}

const std::vector<std::string> kNames = {"jawOpen", "ARKit_mouthSmile_L", "blendShape1.MouthSmileRight", "viseme_aa"};

// AU12 on both sides 0 -> 1 over a second, the jaw (AU26) up to 0.5 and back, AU51 (head turn
// left) up to 1 at 0.5 s, and AU9 (noseSneer, which the rig lacks), at 10 fps; its source an
// absolute path.
Timeline SmallTimeline() {
  Timeline timeline = gltf_test::SmileAndJawTimeline("/home/someone/projects/secret/talk.mien");
  Track& track = timeline.tracks[0];
  Channel turn;
  turn.au = 51;
  turn.curves.push_back({2, {{0.0, 0.0}, {0.5, 1.0}, {1.0, 0.0}}});
  track.channels.push_back(turn);
  Channel sneer;
  sneer.au = 9;
  sneer.side = Side::Left;
  sneer.curves.push_back({3, {{0.0, 0.0}, {1.0, 0.5}}});
  track.channels.push_back(sneer);
  return timeline;
}

const interop::ArkitMapping& Mapping() {
  static const interop::ArkitMapping mapping = [] {
    interop::ArkitMapping m;
    m.rows = {{12, Side::Left, interop::FindArkitShape("mouthSmileLeft"), 1.0, true},
              {12, Side::Right, interop::FindArkitShape("mouthSmileRight"), 1.0, true},
              {26, Side::None, interop::FindArkitShape("jawOpen"), 1.0, true},
              {9, Side::Left, interop::FindArkitShape("noseSneerLeft"), 1.0, true}};
    return m;
  }();
  return mapping;
}

struct Output {
  RigResult result;
  json doc;
  std::string bin;
};

Output Animate(const json& rig, RigOptions options = {}, const Timeline& timeline = SmallTimeline()) {
  Output out;
  options.rig_path = "rig.gltf";
  options.output_path = "out.gltf";
  out.result = AnimateRig(timeline, rig.dump(), Mapping(), options);
  if (!out.result.ok) return out;
  if (options.binary) {
    uint32_t length;
    std::memcpy(&length, out.result.bytes.data() + 12, 4);
    out.doc = json::parse(out.result.bytes.substr(20, length));
    out.bin = out.result.bytes.substr(20 + length + 8);
  } else {
    out.doc = json::parse(out.result.bytes);
    std::string uri = out.doc["buffers"][0]["uri"];
    out.bin = DecodeBase64(uri.substr(uri.find(',') + 1));
  }
  return out;
}

std::vector<float> Floats(const Output& o, int accessor) {
  const json& a = o.doc["accessors"][accessor];
  const json& view = o.doc["bufferViews"][a["bufferView"].get<int>()];
  int per = a["type"] == "VEC4" ? 4 : a["type"] == "VEC3" ? 3 : 1;
  size_t count = a["count"].get<size_t>() * size_t(per);
  std::vector<float> out(count);
  std::memcpy(out.data(), o.bin.data() + view.value("byteOffset", size_t{0}), count * 4);
  return out;
}

std::string Messages(const RigResult& result) {
  std::string out;
  for (const RigMessage& m : result.messages) out += m.message + "\n";
  return out;
}

const RigMessage* Find(const RigResult& result, DiagKind kind) {
  for (const RigMessage& m : result.messages)
    if (m.kind == kind) return &m;
  return nullptr;
}

TEST(RigNames, ArkitTargetsMatchWhateverTheCaseAndPrefix) {
  const int jaw = interop::FindArkitShape("jawOpen");
  for (const char* name : {"jawOpen", "JawOpen", "JAWOPEN", "ARKit_jawOpen", "blendShape1.jawOpen", "Face|jawOpen",
                           "mesh:JawOpen", "bs-jawOpen"})
    EXPECT_EQ(RigTargetShape(name), jaw) << name;
  EXPECT_EQ(RigTargetShape("mouthSmile_L"), interop::FindArkitShape("mouthSmileLeft"));
  EXPECT_EQ(RigTargetShape("ARKit_eyeBlink_R"), interop::FindArkitShape("eyeBlinkRight"));
  for (const char* name : {"viseme_aa", "Key 1", "", "jaw", "jawOpenWide", "_", "blendShape1."})
    EXPECT_EQ(RigTargetShape(name), -1) << name;
}

TEST(RigNames, HeadJointsByTheirLastWord) {
  for (const char* name : {"Head", "head", "HEAD", "mixamorig:Head", "J_Bip_C_Head", "Armature|Head", "rig.head"})
    EXPECT_TRUE(RigJointNamed(name, "head")) << name;
  for (const char* name : {"HeadTop_End", "Forehead", "headset", "Head_M", "", "Skull"})
    EXPECT_FALSE(RigJointNamed(name, "head")) << name;
  EXPECT_TRUE(RigJointNamed("mixamorig:Neck", "neck"));
}

TEST(RigExport, OneNewAnimationOfTheRigsOwnTargetsPlaysTheMappedWeights) {
  const json rig = MakeRig(kNames);
  Output o = Animate(rig);
  ASSERT_TRUE(o.result.ok) << Messages(o.result);
  ASSERT_EQ(o.doc["animations"].size(), 2u);
  const json& animation = o.doc["animations"][1];
  // The script's base name: no folder of the compiling machine reaches the asset.
  EXPECT_EQ(animation["name"], "talk.mien");
  EXPECT_EQ(o.result.bytes.find("/home/someone"), std::string::npos);
  EXPECT_EQ(o.result.animated_meshes, 1u);
  EXPECT_EQ(o.result.matched_targets, 3u);
  EXPECT_EQ(o.result.head_node, "Head");
  ASSERT_EQ(animation["channels"].size(), 2u);
  EXPECT_EQ(animation["channels"][0]["target"], json({{"node", 3}, {"path", "weights"}}));
  EXPECT_EQ(animation["channels"][1]["target"], json({{"node", 2}, {"path", "rotation"}}));
  const json& sampler = animation["samplers"][animation["channels"][0]["sampler"].get<int>()];
  EXPECT_EQ(sampler["interpolation"], "LINEAR");
  std::vector<float> times = Floats(o, sampler["input"].get<int>());
  std::vector<float> weights = Floats(o, sampler["output"].get<int>());
  ASSERT_EQ(times.size(), 11u);
  ASSERT_EQ(weights.size(), 11u * 4);
  const Timeline timeline = SmallTimeline();
  const Track& track = timeline.tracks[0];
  for (size_t f = 0; f < times.size(); ++f) {
    const double t = double(f) / 10;
    EXPECT_FLOAT_EQ(times[f], float(t));
    // Targets in the rig's order: jawOpen (AU26), mouthSmileLeft (AU12_L), mouthSmileRight
    // (AU12_R), and viseme_aa, unmatched, at its rest weight 0.25.
    EXPECT_FLOAT_EQ(weights[f * 4 + 0], float(EvaluateChannel(track.channels[2], t, timeline.blend))) << f;
    EXPECT_FLOAT_EQ(weights[f * 4 + 1], float(EvaluateChannel(track.channels[0], t, timeline.blend))) << f;
    EXPECT_FLOAT_EQ(weights[f * 4 + 2], float(EvaluateChannel(track.channels[1], t, timeline.blend))) << f;
    EXPECT_FLOAT_EQ(weights[f * 4 + 3], 0.25f) << f;
  }
  EXPECT_FLOAT_EQ(weights[5 * 4 + 0], 0.5f);  // Smoothstep: the jaw peaks at 0.5 at t = 0.5.
}

TEST(RigExport, TheHeadTurnsAboutTheScenesUpAxisFromItsRestPose) {
  Output o = Animate(MakeRig(kNames));
  ASSERT_TRUE(o.result.ok) << Messages(o.result);
  const json& animation = o.doc["animations"][1];
  std::vector<float> q = Floats(o, animation["samplers"][animation["channels"][1]["sampler"].get<int>()]["output"]);
  ASSERT_EQ(q.size(), 11u * 4);
  const double s = std::sqrt(0.5);
  const Eigen::Quaterniond armature(s, 0, s, 0), rest(0.995, 0.0998, 0, 0);
  for (size_t f = 0; f < 11; ++f) {
    Eigen::Quaterniond key(q[f * 4 + 3], q[f * 4 + 0], q[f * 4 + 1], q[f * 4 + 2]);
    EXPECT_NEAR(key.norm(), 1.0, 1e-6);
    // World rotation of the head = Armature x Neck (identity) x key; at rest it is Armature x rest.
    // The turn is AU51's value x 30 degrees about +Y (the character's left is +X).
    double au51 = EvaluateChannel(SmallTimeline().tracks[0].channels[3], double(f) / 10, Blend::Max);
    Eigen::Quaterniond expected =
        Eigen::Quaterniond(Eigen::AngleAxisd(au51 * 0.5236, Eigen::Vector3d::UnitY())) * armature * rest.normalized();
    EXPECT_NEAR(std::abs((armature * key).dot(expected)), 1.0, 1e-6) << f;
  }
  // At t = 0 the head is at its rest rotation.
  EXPECT_NEAR(std::abs(Eigen::Quaterniond(q[3], q[0], q[1], q[2]).dot(rest.normalized())), 1.0, 1e-6);
}

TEST(RigExport, EverythingElseInTheFileIsKept) {
  const json rig = MakeRig(kNames);
  Output o = Animate(rig);
  ASSERT_TRUE(o.result.ok) << Messages(o.result);
  EXPECT_EQ(o.doc["nodes"], rig["nodes"]);
  // tinygltf writes a primitive's default mode (4, triangles) and the target of the views that
  // vertex attributes use (34962): the same document for every reader, spelled out.
  json meshes = rig["meshes"];
  for (json& mesh : meshes)
    for (json& primitive : mesh["primitives"])
      if (!primitive.contains("mode")) primitive["mode"] = 4;
  EXPECT_EQ(o.doc["meshes"], meshes);
  EXPECT_EQ(o.doc["materials"], rig["materials"]);
  EXPECT_EQ(o.doc["skins"], rig["skins"]);
  EXPECT_EQ(o.doc["scenes"], rig["scenes"]);
  EXPECT_EQ(o.doc["extensionsUsed"], rig["extensionsUsed"]);
  EXPECT_EQ(o.doc["asset"], rig["asset"]);
  EXPECT_EQ(o.doc["animations"][0], rig["animations"][0]);
  // The original accessors and views are the first ones, as they were (tinygltf leaves out a zero
  // byteOffset, the default), and the original bytes are the start of the buffer.
  for (size_t i = 0; i < rig["accessors"].size(); ++i) EXPECT_EQ(o.doc["accessors"][i], rig["accessors"][i]) << i;
  for (size_t i = 0; i < rig["bufferViews"].size(); ++i) {
    json view = rig["bufferViews"][i];
    if (view["byteOffset"] == 0) view.erase("byteOffset");
    json written = o.doc["bufferViews"][i];
    if (!view.contains("target") && written.value("target", 0) == 34962 && i <= kNames.size()) written.erase("target");
    EXPECT_EQ(written, view) << i;
  }
  std::string uri = rig["buffers"][0]["uri"];
  std::string original = DecodeBase64(uri.substr(uri.find(',') + 1));
  EXPECT_EQ(o.bin.substr(0, original.size()), original);
}

TEST(RigExport, GlbOutputHoldsTheSameDocument) {
  RigOptions options;
  options.binary = true;
  Output glb = Animate(MakeRig(kNames), options);
  ASSERT_TRUE(glb.result.ok) << Messages(glb.result);
  EXPECT_EQ(glb.result.bytes.substr(0, 4), "glTF");
  Output text = Animate(MakeRig(kNames));
  json a = glb.doc, b = text.doc;
  b["buffers"][0].erase("uri");
  EXPECT_EQ(a, b);
  EXPECT_EQ(glb.bin.substr(0, text.bin.size()), text.bin);
  // And a .glb rig read back gives the same again.
  RigOptions again;
  again.rig_path = "rig.glb";
  again.output_path = "out.gltf";
  RigResult twice = AnimateRig(SmallTimeline(), glb.result.bytes, Mapping(), again);
  ASSERT_TRUE(twice.ok) << Messages(twice);
  EXPECT_EQ(json::parse(twice.bytes)["animations"].size(), 3u);
}

TEST(RigExport, UnmatchedChannelsAndTargetsAreNamed) {
  Output o = Animate(MakeRig(kNames));
  ASSERT_TRUE(o.result.ok);
  const RigMessage* channels = Find(o.result, DiagKind::RigChannelsUnmatched);
  ASSERT_NE(channels, nullptr);
  EXPECT_EQ(channels->message,
            "1 of track 0's channels reaches nothing in the rig and is left out: AU9_L (no target noseSneerLeft)");
  const RigMessage* targets = Find(o.result, DiagKind::RigTargetsUnmatched);
  ASSERT_NE(targets, nullptr);
  EXPECT_EQ(targets->message,
            "1 morph target of the rig has no ARKit name and stays at its rest weight: Face:viseme_aa");
  EXPECT_EQ(Find(o.result, DiagKind::RigHeadAmbiguous), nullptr);
}

TEST(RigExport, HeadJointByOptionOrByName) {
  json rig = MakeRig(kNames);
  RigOptions options;
  options.head_node = "Neck";
  Output o = Animate(rig, options);
  ASSERT_TRUE(o.result.ok) << Messages(o.result);
  EXPECT_EQ(o.doc["animations"][1]["channels"][1]["target"]["node"], 1);
  options.head_node = "Skull";
  Output missing = Animate(rig, options);
  EXPECT_FALSE(missing.result.ok);
  ASSERT_NE(Find(missing.result, DiagKind::RigHeadNotFound), nullptr);
  EXPECT_EQ(Find(missing.result, DiagKind::RigHeadNotFound)->message, "--rig-head 'Skull' names no node of the file");
  EXPECT_TRUE(missing.result.bytes.empty());
  // Two heads: the first is used, with a warning that names both.
  rig["nodes"][3]["name"] = "mixamorig:Head";
  Output two = Animate(rig);
  ASSERT_TRUE(two.result.ok);
  const RigMessage* ambiguous = Find(two.result, DiagKind::RigHeadAmbiguous);
  ASSERT_NE(ambiguous, nullptr);
  EXPECT_EQ(ambiguous->message,
            "2 nodes are named like a head joint ('Head', 'mixamorig:Head'); the head AUs turn the first, nodes[2] "
            "(--rig-head NODE picks another)");
}

TEST(RigExport, AHeadGivenByAMatrixBecomesTrs) {
  json rig = MakeRig(kNames);
  rig["nodes"][2].erase("rotation");
  rig["nodes"][2].erase("translation");
  rig["nodes"][2]["matrix"] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0.1, 0, 1};
  Output o = Animate(rig);
  ASSERT_TRUE(o.result.ok) << Messages(o.result);
  EXPECT_FALSE(o.doc["nodes"][2].contains("matrix"));
  EXPECT_EQ(o.doc["nodes"][2]["translation"], json({0, 0.1, 0}));
  rig["nodes"][2]["matrix"] = {1, 0, 0, 0, 0.5, 1, 0, 0, 0, 0, 1, 0, 0, 0.1, 0, 1};  // Shear.
  Output sheared = Animate(rig);
  ASSERT_NE(Find(sheared.result, DiagKind::RigHeadNotFound), nullptr) << Messages(sheared.result);
}

TEST(RigExport, ARigWithoutArkitNamesOrHeadHasNothingToAnimate) {
  json rig = MakeRig({"Key 1", "Key 2"});
  rig["nodes"][2]["name"] = "Bone.002";
  rig["nodes"][1]["name"] = "Bone.001";
  Output o = Animate(rig);
  EXPECT_FALSE(o.result.ok);
  ASSERT_NE(Find(o.result, DiagKind::RigNothingToAnimate), nullptr) << Messages(o.result);
  EXPECT_EQ(Find(o.result, DiagKind::RigNothingToAnimate)->message,
            "no morph target of the rig has an ARKit name and it has no head joint");
}

TEST(RigExport, BadFilesAreRefusedWithTheReason) {
  auto refused = [](const std::string& bytes, DiagKind kind, RigLimits limits = {}) {
    RigOptions options;
    options.rig_path = "rig.glb";
    options.limits = limits;
    RigResult r = AnimateRig(SmallTimeline(), bytes, Mapping(), options);
    EXPECT_FALSE(r.ok);
    EXPECT_TRUE(r.bytes.empty());
    const RigMessage* m = Find(r, kind);
    EXPECT_NE(m, nullptr) << Messages(r);
    return m ? m->message : Messages(r);
  };
  EXPECT_EQ(refused("not json", DiagKind::RigUnreadable),
            "the glTF JSON is malformed at byte 2: "
            "[json.exception.parse_error.101] parse error at line 1, column 2: syntax error while parsing value - "
            "invalid literal; last read: 'no'");
  EXPECT_EQ(refused("glTF\x02", DiagKind::RigUnreadable), "the GLB file is 5 bytes, shorter than its 20-byte header");
  // The parser quotes the bytes it read: outside ASCII they are escaped, so the message is UTF-8.
  EXPECT_EQ(refused("{\"asset\":\xB8}", DiagKind::RigUnreadable),
            "the glTF JSON is malformed at byte 10: [json.exception.parse_error.101] parse error at line 1, column 10: "
            "syntax error while parsing value - invalid literal; last read: '\"asset\":\\xB8'");
  RigOptions glb_options;
  glb_options.binary = true;
  std::string glb = Animate(MakeRig(kNames), glb_options).result.bytes;
  EXPECT_EQ(refused(glb.substr(0, glb.size() / 2), DiagKind::RigUnreadable),
            "the GLB header gives a length of " + std::to_string(glb.size()) + " bytes, but the file has " +
                std::to_string(glb.size() / 2));
  const json rig = MakeRig(kNames);
  RigLimits small;
  small.max_nodes = 3;
  EXPECT_EQ(refused(rig.dump(), DiagKind::RigTooLarge, small), "the file has 4 nodes; the limit is 3");
  small = {};
  small.max_morph_targets = 3;
  EXPECT_EQ(refused(rig.dump(), DiagKind::RigTooLarge, small),
            "the file has 4 morph targets over all its primitives; the limit is 3");
  small = {};
  small.max_accessors = 2;
  EXPECT_EQ(refused(rig.dump(), DiagKind::RigTooLarge, small), "the file has 8 accessors; the limit is 2");
  small = {};
  small.max_file_bytes = 100;
  EXPECT_EQ(refused(rig.dump(), DiagKind::RigTooLarge, small).rfind("the file is ", 0), 0u);
  std::string deep = "{\"asset\":{\"version\":\"2.0\"},\"extras\":" + std::string(70, '[') + std::string(70, ']') + "}";
  EXPECT_EQ(refused(deep, DiagKind::RigTooLarge), "the glTF JSON is nested deeper than 64 levels (the limit)");
  json bad = rig;
  bad["bufferViews"][1]["byteOffset"] = 1000000;
  EXPECT_EQ(refused(bad.dump(), DiagKind::RigUnreadable)
                .rfind("bufferViews[1] covers bytes 1000000 to 1000036 of buffer 0", 0),
            0u);
  bad = rig;
  bad["bufferViews"][0]["buffer"] = 3;
  EXPECT_EQ(refused(bad.dump(), DiagKind::RigUnreadable), "bufferViews[0] names buffer 3, but the file has 1 buffer");
  bad = rig;
  bad["bufferViews"][0]["extensions"] = {{"EXT_meshopt_compression", {{"buffer", 0}}}};
  EXPECT_EQ(refused(bad.dump(), DiagKind::RigUnsupported),
            "bufferViews[0] has the extension EXT_meshopt_compression, which the glTF library (tinygltf 2.7) does not "
            "keep on bufferViews; the output would lose it");
  bad = rig;
  bad["nodes"][2]["children"] = {1};
  EXPECT_EQ(refused(bad.dump(), DiagKind::RigUnreadable),
            "nodes[2] has child 1, which is not a node of its own (the nodes must form trees)");
  bad = rig;
  bad["nodes"][3]["mesh"] = 7;
  EXPECT_EQ(refused(bad.dump(), DiagKind::RigUnreadable), "nodes[3] names mesh 7, but the file has 1 meshes");
  bad = rig;
  bad.erase("asset");
  EXPECT_FALSE(refused(bad.dump(), DiagKind::RigUnreadable).empty());
  bad = rig;
  bad["buffers"][0]["uri"] = "missing.bin";
  EXPECT_FALSE(refused(bad.dump(), DiagKind::RigUnreadable).empty());
}

TEST(RigExport, ImagesAndExternalBuffersAreCarriedThrough) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("mien_rig_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "avatar" / "textures");
  fs::create_directories(dir / "out");
  json rig = MakeRig(kNames);
  // The buffer in a .bin beside the .gltf, and three images: an external file in a subfolder
  // (with a space in its name), a PNG in a data URI, one in a buffer view.
  std::string uri = rig["buffers"][0]["uri"];
  std::string bin = DecodeBase64(uri.substr(uri.find(',') + 1));
  const std::string png = std::string("\x89PNG\r\n\x1a\n", 8) + "not really a picture";
  const size_t png_at = bin.size();
  bin += png;
  while (bin.size() % 4) bin += '\0';
  rig["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", png_at}, {"byteLength", png.size()}});
  rig["buffers"][0] = {{"byteLength", bin.size()}, {"uri", "avatar.bin"}};
  rig["images"] = {{{"uri", "textures/skin%20albedo.png"}},
                   {{"uri", "data:image/png;base64," + Base64(png.data(), png.size())}},
                   {{"bufferView", rig["bufferViews"].size() - 1}, {"mimeType", "image/png"}}};
  std::ofstream(dir / "avatar" / "avatar.bin", std::ios::binary) << bin;
  RigOptions options;
  options.rig_path = (dir / "avatar" / "avatar.gltf").string();
  options.output_path = (dir / "out" / "animated.gltf").string();
  RigResult result = AnimateRig(SmallTimeline(), rig.dump(), Mapping(), options);
  ASSERT_TRUE(result.ok) << Messages(result);
  json doc = json::parse(result.bytes);
  // The external texture is found from the output's folder; the other two keep their bytes.
  EXPECT_EQ(doc["images"][0]["uri"], "../avatar/textures/skin%20albedo.png");
  EXPECT_EQ(doc["images"][1]["uri"], rig["images"][1]["uri"]);
  EXPECT_EQ(doc["images"][2], rig["images"][2]);
  // The .bin is inlined whole, the animation's data after it.
  std::string out_uri = doc["buffers"][0]["uri"];
  EXPECT_EQ(out_uri.rfind("data:application/octet-stream;base64,", 0), 0u);
  EXPECT_EQ(DecodeBase64(out_uri.substr(out_uri.find(',') + 1)).substr(0, bin.size()), bin);
  // Written into the rig's own folder, the URI is as it was.
  options.output_path = (dir / "avatar" / "animated.gltf").string();
  result = AnimateRig(SmallTimeline(), rig.dump(), Mapping(), options);
  ASSERT_TRUE(result.ok) << Messages(result);
  EXPECT_EQ(json::parse(result.bytes)["images"][0]["uri"], "textures/skin%20albedo.png");
  // Only files in the rig's folder are read: a buffer outside it would be copied into the output.
  std::ofstream(dir / "secret.bin", std::ios::binary) << bin;
  for (const char* outside : {"../secret.bin", "textures/../../secret.bin"}) {
    json escaping = rig;
    escaping["buffers"][0]["uri"] = outside;
    RigResult refused = AnimateRig(SmallTimeline(), escaping.dump(), Mapping(), options);
    EXPECT_FALSE(refused.ok) << outside;
    ASSERT_NE(Find(refused, DiagKind::RigUnreadable), nullptr) << Messages(refused);
    EXPECT_NE(Find(refused, DiagKind::RigUnreadable)->message.find("outside the rig's folder"), std::string::npos)
        << Messages(refused);
  }
  json absolute = rig;
  absolute["buffers"][0]["uri"] = (dir / "secret.bin").string();
  EXPECT_FALSE(AnimateRig(SmallTimeline(), absolute.dump(), Mapping(), options).ok);
  // External buffers count against their own limit.
  options.limits.max_external_bytes = 16;
  result = AnimateRig(SmallTimeline(), rig.dump(), Mapping(), options);
  EXPECT_FALSE(result.ok);
  ASSERT_NE(Find(result, DiagKind::RigTooLarge), nullptr) << Messages(result);
  fs::remove_all(dir);
}

TEST(RigExport, CamerasWithoutAFarPlaneStayInfinite) {
  // tinygltf 2.7 writes a missing perspective zfar as 0, which glTF forbids; the writer takes it out.
  json rig = MakeRig(kNames);
  rig["cameras"] = {
      {{"type", "perspective"}, {"perspective", {{"yfov", 0.8}, {"znear", 0.01}}}},
      {{"type", "perspective"}, {"perspective", {{"yfov", 0.8}, {"znear", 0.01}, {"zfar", 100.0}}}},
      {{"type", "orthographic"}, {"orthographic", {{"xmag", 1.0}, {"ymag", 1.0}, {"znear", 0.0}, {"zfar", 10.0}}}}};
  rig["nodes"][0]["camera"] = 0;
  for (bool binary : {false, true}) {
    RigOptions options;
    options.binary = binary;
    Output o = Animate(rig, options);
    ASSERT_TRUE(o.result.ok) << Messages(o.result);
    EXPECT_EQ(o.doc["cameras"], rig["cameras"]) << binary;
    EXPECT_EQ(o.doc["animations"].size(), 2u);
    if (binary) {
      uint32_t total, json_length, bin_length;
      std::memcpy(&total, o.result.bytes.data() + 8, 4);
      std::memcpy(&json_length, o.result.bytes.data() + 12, 4);
      std::memcpy(&bin_length, o.result.bytes.data() + 20 + json_length, 4);
      EXPECT_EQ(total, o.result.bytes.size());
      EXPECT_EQ(json_length % 4, 0u);
      EXPECT_EQ(20 + json_length + 8 + bin_length, o.result.bytes.size());
      EXPECT_EQ(o.result.bytes.substr(20 + json_length + 4, 4), std::string("BIN\0", 4));
    }
  }
}

TEST(RigExport, TargetsNamedOnTheirAccessorsAsUnityWritesThem) {
  // Khronos' AnimatedMorphCube (glTF Tools for Unity, CC0; tests/data/gltf/README.md) names its
  // targets "thin" and "angle" on their accessors; its .bin is made here at its declared length.
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("mien_rig_cube_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ifstream in(fs::path(MIEN_GLTF_TEST_DATA) / "AnimatedMorphCube.gltf");
  json cube = json::parse(in);
  std::ofstream(dir / "AnimatedMorphCube.bin", std::ios::binary) << std::string(4284, '\0');
  RigOptions options;
  options.rig_path = (dir / "AnimatedMorphCube.gltf").string();
  options.output_path = (dir / "out.gltf").string();
  RigResult plain = AnimateRig(SmallTimeline(), cube.dump(), Mapping(), options);
  EXPECT_FALSE(plain.ok);
  ASSERT_NE(Find(plain, DiagKind::RigTargetsUnmatched), nullptr) << Messages(plain);
  EXPECT_EQ(Find(plain, DiagKind::RigTargetsUnmatched)->message,
            "2 morph targets of the rig have no ARKit name and stay at their rest weight: Cube:thin, Cube:angle");
  ASSERT_NE(Find(plain, DiagKind::RigNothingToAnimate), nullptr);
  // The same file with ARKit names on those accessors is animated, its own clip kept.
  for (int a : {3, 4, 5}) cube["accessors"][a]["name"] = "jawOpen";
  for (int a : {6, 7, 8}) cube["accessors"][a]["name"] = "mouthSmileLeft";
  RigResult named = AnimateRig(SmallTimeline(), cube.dump(), Mapping(), options);
  ASSERT_TRUE(named.ok) << Messages(named);
  json doc = json::parse(named.bytes);
  ASSERT_EQ(doc["animations"].size(), 2u);
  EXPECT_EQ(doc["animations"][0]["name"], "Square");
  EXPECT_EQ(doc["animations"][1]["channels"][0]["target"], json({{"node", 0}, {"path", "weights"}}));
  EXPECT_EQ(named.matched_targets, 2u);
  EXPECT_EQ(doc["materials"], cube["materials"]);
  fs::remove_all(dir);
}

TEST(RigExport, AnOverlongAnimationIsRefusedBeforeItIsMade) {
  RigOptions options;
  options.limits.max_animation_values = 40;  // 11 frames x (4 weights + 4 rotation) = 88.
  Output o = Animate(MakeRig(kNames), options);
  EXPECT_FALSE(o.result.ok);
  ASSERT_NE(Find(o.result, DiagKind::OutputTooLarge), nullptr);
  EXPECT_EQ(Find(o.result, DiagKind::OutputTooLarge)->message,
            "11 frames x 8 animated values is more than the limit of 40 for the rig's animation");
}

}  // namespace
}  // namespace mien::runtime::rig_tests
