// mien_preview: the page assembly contract (docs/preview-bundle.md, "Assembling the page") and the
// bundle writer on a hand-made face whose every number is known.
#include <cstring>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "mien/preview/bundle.h"
#include "mien/preview/inspect.h"
#include "mien/preview/page.h"
#include "mien/runtime/deform.h"
#include "mien/runtime/head.h"
#include "mien/runtime/inspect.h"
#include "mien/runtime/validate.h"

namespace mien::preview {
namespace {

using nlohmann::json;

std::string Decode(const std::string& b64) {
  std::string out;
  // Unsigned, so that the bits shifted out of the top wrap (defined) instead of overflowing an
  // int (undefined, found by UBSan): only the low 14 bits are ever read.
  unsigned value = 0;
  int bits = -8;
  for (char c : b64) {
    const char* p = std::strchr("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/", c);
    if (!p || c == 0) break;
    value = (value << 6) | unsigned(p - "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/");
    bits += 6;
    if (bits >= 0) {
      out += char((value >> bits) & 0xff);
      bits -= 8;
    }
  }
  return out;
}

template <typename T>
std::vector<T> DecodeArray(const json& b64) {
  std::string bytes = Decode(b64.get<std::string>());
  std::vector<T> out(bytes.size() / sizeof(T));
  std::memcpy(out.data(), bytes.data(), out.size() * sizeof(T));
  return out;
}

TEST(PreviewPage, ReplacesEachMarkerLineWholeAndDropsOneTrailingNewline) {
  std::string page, error;
  ASSERT_TRUE(AssemblePage("a\n  /*@@MIEN:x@@*/ tail\nb\n@@MIEN:y@@\n", {{"x", "X1\nX2\n\n"}, {"y", "Y"}}, page, error))
      << error;
  EXPECT_EQ(page, "a\nX1\nX2\n\nb\nY\n");
}

TEST(PreviewPage, RefusesWhatWouldBreakTheElementWithTheReferenceMessages) {
  std::string page, error;
  EXPECT_FALSE(AssemblePage("@@MIEN:a@@", {{"a", "x</SCRIPT>"}}, page, error));
  EXPECT_EQ(error, "a contains </script, which would end or confuse its element; it cannot be inlined");
  EXPECT_FALSE(AssemblePage("@@MIEN:a@@", {{"a", "</Style"}}, page, error));
  EXPECT_EQ(error, "a contains </style, which would end or confuse its element; it cannot be inlined");
  EXPECT_FALSE(AssemblePage("@@MIEN:a@@", {{"a", "<!-- x"}}, page, error));
  EXPECT_EQ(error, "a contains <!--, which would end or confuse its element; it cannot be inlined");
  EXPECT_FALSE(AssemblePage("@@MIEN:a@@\n@@MIEN:b@@", {{"a", ""}}, page, error));
  EXPECT_EQ(error, "template marker @@MIEN:b@@ has no part");
  EXPECT_FALSE(AssemblePage("@@MIEN:a@@", {{"a", ""}, {"c", ""}}, page, error));
  EXPECT_EQ(error, "part c has no marker in the template");
}

TEST(PreviewPage, EscapedBundleCannotEndItsScript) {
  std::string escaped = EscapeBundleJson(R"({"t":"</script><!--"})");
  EXPECT_EQ(escaped, R"({"t":"\u003c/script>\u003c!--"})");
  EXPECT_EQ(json::parse(escaped)["t"], "</script><!--");
  std::string page, error;
  EXPECT_TRUE(AssemblePage("@@MIEN:b@@", {{"b", escaped}}, page, error)) << error;
}

TEST(PreviewPage, EmbeddedTemplateHasTheFiveMarkers) {
  std::string page, error;
  ThreeFiles three{"", "// core\n", "// module './three.core.js'\n"};
  ASSERT_TRUE(BuildPage("{}", three, page, error)) << error;
  EXPECT_EQ(page.find("@@MIEN:"), std::string::npos);
  EXPECT_NE(page.find("// module './three.core.js'"), std::string::npos);
  EXPECT_NE(page.find(std::string(ViewerScript()).substr(0, 200)), std::string::npos);
}

// A square of four vertices in cm; one linear-free sampled unit (AU12 left) raises vertex 3 by
// 0.5 cm and vertex 2 by 0.001 cm (0.01 mm: under the sparse threshold); AU26 has no unit.
struct Fixture {
  runtime::Face face;
  Timeline timeline;
  Fixture() {
    face.name = "test face";
    face.mesh.vertices.resize(4, 3);
    face.mesh.vertices << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0;
    face.mesh.faces = {{0, 1, 2, 3}};
    runtime::AuUnit unit;
    unit.au = 12;
    unit.side = Side::Left;
    unit.form = runtime::AuForm::Sampled;
    unit.sampled.vertex_count = 4;
    unit.sampled.indices = {2, 3};
    unit.sampled.deltas.resize(2, 3);
    unit.sampled.deltas << 0, 0.001f, 0, 0, 0.5f, 0;
    face.model.units_list.push_back(unit);
    timeline.fps = 10;
    timeline.duration = 0.2;
    Track track;
    track.speaker = "ANNA";
    track.words = {{"Hi", 0.0, 0.2}};
    InstanceRecord record;
    record.emblem = "smile";
    record.start = 0, record.attack_peak = 0.1, record.relax = 0.15, record.end = 0.2;
    track.instances.push_back(record);
    Channel smile{12, Side::Left, {{0, {{0.0, 0.0}, {0.1, 1.5}, {0.2, 0.5}}}}, {}};
    Channel jaw{26, Side::None, {{0, {{0.0, 0.2}}}}, {}};
    track.channels = {smile, jaw};
    timeline.tracks.push_back(track);
  }
};

TEST(PreviewBundle, CarriesTheRuntimesWeightsAndFields) {
  Fixture f;
  SourceManager sources;
  Diagnostics diagnostics(sources);
  BundleInput input;
  input.timeline = &f.timeline;
  input.face = &f.face;
  input.has_script = true;
  input.script_file = "hi.mien";
  input.script_text = "[smile] Hi";
  input.sources = {{{ByteRange{8, 10}}, {ByteRange{0, 7}}}};
  input.wav = "RIFF0000WAVE";
  std::string text;
  BundleSummary summary;
  ASSERT_TRUE(MakeBundle(input, "out.html", text, summary, diagnostics));
  json b = json::parse(text);
  EXPECT_EQ(b["format"], "mien-preview-bundle");
  EXPECT_EQ(b["version"], 1);
  EXPECT_EQ(b["frames"], 3);
  EXPECT_EQ(summary.frames, 3);
  EXPECT_EQ(b["title"], "hi.mien");
  EXPECT_EQ(b["mesh"]["vertices"], 4);
  EXPECT_EQ(DecodeArray<uint32_t>(b["mesh"]["indices"]), (std::vector<uint32_t>{0, 1, 2, 0, 2, 3}));
  EXPECT_EQ(DecodeArray<float>(b["mesh"]["positions"])[7], 1.0f);
  // One morph: the driven unit, sparse with only the vertex that moves more than 0.05 mm.
  ASSERT_EQ(b["morphs"].size(), 1u);
  EXPECT_EQ(b["morphs"][0]["name"], "AU12_L");
  EXPECT_EQ(DecodeArray<uint32_t>(b["morphs"][0]["indices"]), (std::vector<uint32_t>{3}));
  EXPECT_EQ(DecodeArray<float>(b["morphs"][0]["deltas"]), (std::vector<float>{0, 0.5f, 0}));
  // Weights: UnitDrive::Evaluate, the intensities `mien render` deforms by (clamped to 1).
  std::vector<const runtime::AuUnit*> units = {&f.face.model.units_list[0]};
  runtime::UnitDrive drive(f.face.model, units, f.timeline.tracks[0]);
  std::vector<float> weights = DecodeArray<float>(b["tracks"][0]["weights"]);
  ASSERT_EQ(weights.size(), 3u);
  std::vector<double> tau;
  for (int frame = 0; frame < 3; ++frame) {
    drive.Evaluate(f.timeline, frame, tau);
    EXPECT_EQ(weights[size_t(frame)], float(tau[0])) << frame;
  }
  EXPECT_EQ(weights[1], 1.0f);  // 1.5 clamped, as the renderer clamps.
  EXPECT_EQ(weights[2], 0.5f);
  const json& track = b["tracks"][0];
  EXPECT_EQ(track["speaker"], "ANNA");
  EXPECT_EQ(track["words"][0]["source"], json::array({8, 10}));
  EXPECT_EQ(track["emblems"][0]["source"], json::array({0, 7}));
  EXPECT_EQ(track["emblems"][0]["apex"], 0.1);
  // The plotted channels are the timeline's samples, unclamped, with their driving instances.
  ASSERT_EQ(track["channels"].size(), 2u);
  EXPECT_EQ(DecodeArray<float>(track["channels"][0]["samples"]), (std::vector<float>{0, 1.5f, 0.5f}));
  EXPECT_EQ(track["channels"][0]["instances"], json::array({0}));
  EXPECT_EQ(track["channels"][1]["side"], "");
  EXPECT_EQ(Decode(b["audio"]["data"]), "RIFF0000WAVE");
  EXPECT_EQ(b["script"]["text"], "[smile] Hi");
  // AU26 has no unit: a warning naming the face, and no morph for it.
  ASSERT_EQ(diagnostics.all().size(), 1u);
  EXPECT_EQ(diagnostics.all()[0].kind, DiagKind::AuNotInModel);
  EXPECT_EQ(diagnostics.all()[0].path, "test face");
  EXPECT_NE(diagnostics.all()[0].message.find("AU26 of ANNA"), std::string::npos);
}

TEST(PreviewBundle, RefusesAnOversizedBundleBeforeEncoding) {
  Fixture f;
  // Within the timeline's bounds (8.6 M frames x 2 channels < 2^26 samples), but 8.6 M frames of
  // one weight and two channels' samples is 138 MB of base64.
  f.timeline.fps = 100;
  f.timeline.duration = 86400;
  SourceManager sources;
  Diagnostics diagnostics(sources);
  BundleInput input;
  input.timeline = &f.timeline;
  input.face = &f.face;
  std::string text;
  BundleSummary summary;
  EXPECT_FALSE(MakeBundle(input, "out.html", text, summary, diagnostics));
  EXPECT_TRUE(text.empty());
  ASSERT_TRUE(diagnostics.has_errors());
  const Diagnostic& d = diagnostics.all().back();
  EXPECT_EQ(d.kind, DiagKind::OutputTooLarge);
  EXPECT_EQ(d.path, "out.html");
}

// The inspect member of a face with one linear unit (AU1 left) beside the sampled AU12: phi and Psi
// are the runtime's maps as float32, the arrows its ArrowVertices, and the true shape's row is
// byte for byte what `mien validate --json` writes for it (ValidationJson).
TEST(PreviewInspect, CarriesTheRuntimesMapsAndValidatesFigures) {
  Fixture f;
  runtime::AuUnit brow;
  brow.au = 1;
  brow.side = Side::Left;
  brow.psi.c << 0, M_PI / 2;  // Up (+y).
  brow.phi.eta = 0.3;
  brow.phi.m << 1, 1, 0;
  f.face.model.units_list.push_back(brow);
  const runtime::AuUnit& unit = f.face.model.units_list.back();
  InspectInput input;
  input.face = &f.face;
  InspectTruth truth;
  truth.unit = &unit;
  truth.vertices = {1, 2, 3};
  runtime::Positions points(3, 3), moved(3, 3);
  for (int i = 0; i < 3; ++i) points.row(i) = f.face.mesh.vertices.row(i + 1);
  moved << 0, 0.1, 0, 0, 0.25, 0, 0, 0.1, 0;
  truth.errors = runtime::VertexErrors(unit, points, moved);
  truth.row = runtime::ValidateUnit(unit, points, moved, input.options);
  truth.row.name = "AU1_L (brow)";
  input.truths = {truth};
  input.scored_text = "vertices 1-3";
  SourceManager sources;
  Diagnostics diagnostics(sources);
  std::string text;
  ASSERT_TRUE(MakeInspect(input, "inspect.html", text, diagnostics));
  const json doc = json::parse(text);
  ASSERT_EQ(doc["units"].size(), 2u);
  const json& u = doc["units"][1];
  EXPECT_EQ(u["name"], "AU1_L");
  EXPECT_EQ(u["form"], "linear");
  const std::vector<float> phi = DecodeArray<float>(u["phi"]), psi = DecodeArray<float>(u["psi"]);
  const Eigen::VectorXd want_phi = runtime::DensityMap(unit, f.face.mesh.vertices);
  ASSERT_EQ(phi.size(), 4u);
  ASSERT_EQ(psi.size(), 12u);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(phi[size_t(i)], float(want_phi(i))) << i;
    EXPECT_NEAR(psi[size_t(3 * i + 1)], 1.0f, 1e-6) << i;
  }
  EXPECT_EQ(DecodeArray<uint32_t>(u["arrows"]), (std::vector<uint32_t>{0, 1, 2, 3}));
  ASSERT_EQ(u["truths"].size(), 1u);
  EXPECT_EQ(DecodeArray<uint32_t>(u["truths"][0]["vertices"]), (std::vector<uint32_t>{1, 2, 3}));
  const std::vector<float> errors = DecodeArray<float>(u["truths"][0]["errors"]);
  ASSERT_EQ(errors.size(), 3u);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(errors[size_t(i)], float(truth.errors(i)));
  const json validate = json::parse(runtime::ValidationJson({truth.row}, input.options, input.scored_text));
  EXPECT_EQ(u["truths"][0]["row"], validate["rows"][0]);
  EXPECT_EQ(doc["validation"]["summary"], validate["summary"]);
  EXPECT_EQ(doc["validation"]["vertices"], "vertices 1-3");
  // The sampled unit has no truth; its map is the length of its displacement at tau = 1.
  EXPECT_FALSE(doc["units"][0].contains("truths"));
  EXPECT_EQ(DecodeArray<float>(doc["units"][0]["phi"]), (std::vector<float>{0, 0, 0.001f, 0.5f}));

  // Spliced into a bundle as its last member, the whole stays one JSON document.
  BundleInput bundle_input;
  bundle_input.timeline = &f.timeline;
  bundle_input.face = &f.face;
  bundle_input.inspect_json = text;
  std::string bundle;
  BundleSummary summary;
  ASSERT_TRUE(MakeBundle(bundle_input, "inspect.html", bundle, summary, diagnostics));
  EXPECT_EQ(json::parse(bundle)["inspect"], doc);
}

TEST(PreviewInspect, RefusesTooLargeAModelAndForeignVerticesBeforeTheWork) {
  Fixture f;
  // 1000 vertices x 2001 units: 1000 products past the limit.
  f.face.mesh.vertices = runtime::Positions::Zero(1000, 3);
  f.face.model.units_list.resize(2001, f.face.model.units_list[0]);
  InspectInput input;
  input.face = &f.face;
  SourceManager sources;
  Diagnostics diagnostics(sources);
  std::string text;
  EXPECT_FALSE(MakeInspect(input, "big.html", text, diagnostics));
  EXPECT_TRUE(text.empty());
  ASSERT_EQ(diagnostics.all().size(), 1u);
  EXPECT_EQ(diagnostics.all()[0].kind, DiagKind::OutputTooLarge);
  EXPECT_EQ(diagnostics.all()[0].path, "big.html");
  EXPECT_EQ(diagnostics.all()[0].message,
            "inspecting 2001 units on 1000 vertices is 2001000 vertex x unit products, more than the limit of 2000000 "
            "(docs/limits.md)");

  Fixture g;
  InspectTruth truth;
  truth.unit = &g.face.model.units_list[0];
  truth.vertices = {0, 4};
  truth.errors = Eigen::VectorXd::Zero(2);
  input.face = &g.face;
  input.truths = {truth};
  Diagnostics again(sources);
  EXPECT_FALSE(MakeInspect(input, "x.html", text, again));
  ASSERT_EQ(again.all().size(), 1u);
  EXPECT_EQ(again.all()[0].kind, DiagKind::TopologyMismatch);
  EXPECT_EQ(again.all()[0].message, "the true shapes are scored on vertex 4, but the face has 4 vertices");
}

TEST(PreviewBundle, DefaultHeadPartsCoverEveryTriangle) {
  std::string error;
  std::optional<runtime::Head> head = runtime::LoadBuiltinHead(error);
  ASSERT_TRUE(head) << error;
  std::vector<std::string> roles;
  std::vector<uint8_t> parts;
  ASSERT_TRUE(DefaultHeadParts(head->mesh, roles, parts, error)) << error;
  size_t triangles = 0;
  for (const auto& face : head->mesh.faces) triangles += face.size() - 2;
  EXPECT_EQ(parts.size(), triangles);
  std::vector<int> count(roles.size());
  for (uint8_t p : parts) {
    ASSERT_LT(p, roles.size());
    ++count[p];
  }
  for (size_t r = 0; r < roles.size(); ++r) EXPECT_GT(count[r], 0) << roles[r];
}

}  // namespace
}  // namespace mien::preview
