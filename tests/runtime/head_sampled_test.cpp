// The sampled unit form: JSON round trip and refusals, old files still read, the Deformer against
// the naive evaluation, the turning order, and a model measured on another mesh refused.
#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Geometry>

#include "mien/runtime/deform.h"
#include "mien/runtime/model_io.h"
#include "model_test_util.h"
#include "test_util.h"

namespace mien::runtime {
namespace {

using testing::ParseModelText;

constexpr double kPi = 3.14159265358979323846;

// A line of 40 vertices along x: a sampled unit moving a few scattered ones (with gaps wider and
// narrower than the Deformer's run gap) and a screw turning the last ten about the z axis.
AuUnit SampledJaw() {
  AuUnit unit;
  unit.au = 27;
  unit.form = AuForm::Sampled;
  SampledField& f = unit.sampled;
  f.vertex_count = 40;
  f.indices = {1, 2, 5, 30, 39};
  f.deltas.resize(5, 3);
  f.deltas << 0, 1, 0, 0, 0.5, 0, 0.25, 0, 0, 0, 0, -1, 1, 1, 1;
  for (int i = 30; i < 40; ++i) {
    f.turn_indices.push_back(i);
    f.turn_weights.push_back(i < 35 ? 0.5f : 1.0f);
  }
  f.pivot << 30, 0, 0;
  f.axis << 0, 0, 1;
  f.angle_rad = 0.4;
  f.slide = 0.1;
  unit.fit.method = "sampled";
  unit.fit.point_count = 5;
  return unit;
}

Positions Line() {
  Positions p(40, 3);
  for (int i = 0; i < 40; ++i) p.row(i) << i, 0.1 * i, 0;
  return p;
}

TEST(HeadSampled, JsonRoundTrip) {
  AuModel model;
  model.units_list = {SampledJaw()};
  const std::string json = ModelToJson(model);
  EXPECT_NE(json.find("\"version\": 2"), std::string::npos);
  EXPECT_NE(json.find("\"form\": \"sampled\""), std::string::npos);
  auto p = ParseModelText(json);
  ASSERT_TRUE(p->model) << p->text();
  const SampledField& a = model.units_list[0].sampled;
  const SampledField& b = p->model->units_list[0].sampled;
  EXPECT_EQ(p->model->units_list[0].form, AuForm::Sampled);
  EXPECT_EQ(b.vertex_count, 40);
  EXPECT_EQ(b.indices, a.indices);
  EXPECT_EQ(b.deltas, a.deltas);
  EXPECT_EQ(b.turn_indices, a.turn_indices);
  EXPECT_EQ(b.turn_weights, a.turn_weights);
  EXPECT_EQ(b.pivot, a.pivot);
  EXPECT_EQ(b.axis, a.axis);
  EXPECT_EQ(b.angle_rad, a.angle_rad);
  EXPECT_EQ(b.slide, a.slide);
  EXPECT_EQ(ModelToJson(*p->model), json);  // Writing what was read gives the same bytes.
}

TEST(HeadSampled, VersionOneStillReadsAndCannotBeSampled) {
  const std::string rotation =
      "{\"au\":26,\"side\":\"\",\"form\":\"rotation\",\"rotation\":{\"pivot\":[0,0,0],\"axis\":[1,0,0],"
      "\"max_angle_rad\":0.1,\"falloff_direction\":[0,-1,0],\"full_at\":1,\"zero_at\":0}}";
  auto old = ParseModelText("{\"format\":\"mien-au-model\",\"version\":1,\"aus\":[" + rotation + "]}");
  ASSERT_TRUE(old->model) << old->text();
  EXPECT_EQ(old->model->units_list[0].form, AuForm::Rotation);
  const std::string sampled =
      "{\"au\":27,\"side\":\"\",\"form\":\"sampled\",\"sampled\":{\"vertex_count\":3,\"indices\":[0],\"deltas\":[1,2,3]"
      "}}";
  auto v1 = ParseModelText("{\"format\":\"mien-au-model\",\"version\":1,\"aus\":[" + sampled + "]}");
  EXPECT_FALSE(v1->model);
  EXPECT_NE(v1->text().find("aus[0].form: must be \"linear\" or \"rotation\" (version 1)"), std::string::npos)
      << v1->text();
  auto v3 = ParseModelText("{\"format\":\"mien-au-model\",\"version\":3,\"aus\":[]}");
  EXPECT_NE(v3->text().find("version: this build reads versions 1 to 2"), std::string::npos) << v3->text();
}

TEST(HeadSampled, RefusesBadSampledUnits) {
  auto refusal = [](const std::string& sampled) {
    auto p = ParseModelText(
        "{\"format\":\"mien-au-model\",\"version\":2,\"aus\":[{\"au\":27,\"side\":\"\",\"form\":\"sampled\","
        "\"sampled\":" +
        sampled + "}]}");
    EXPECT_FALSE(p->model);
    return p->text();
  };
  auto has = [](const std::string& text, const std::string& what) { return text.find(what) != std::string::npos; };
  std::string t = refusal("{\"vertex_count\":3,\"indices\":[0,2,1],\"deltas\":[0,0,0,0,0,0,0,0,0]}");
  EXPECT_TRUE(has(t, "aus[0].sampled.indices[2]: indices must be strictly increasing")) << t;
  t = refusal("{\"vertex_count\":3,\"indices\":[3],\"deltas\":[0,0,0]}");
  EXPECT_TRUE(has(t, "aus[0].sampled.indices[0]: 3 is not a vertex index below 3")) << t;
  t = refusal("{\"vertex_count\":3,\"indices\":[0,1],\"deltas\":[0,0,0]}");
  EXPECT_TRUE(has(t, "aus[0].sampled.deltas: expected an array of 6 numbers")) << t;
  t = refusal("{\"vertex_count\":0,\"indices\":[],\"deltas\":[]}");
  EXPECT_TRUE(has(t, "aus[0].sampled.vertex_count: 0 is not 1-5000000")) << t;
  t = refusal("{\"vertex_count\":3,\"indices\":[0,1,2,2],\"deltas\":[]}");
  EXPECT_TRUE(has(t, "aus[0].sampled.indices: more than vertex_count (3) entries")) << t;
  t = refusal(
      "{\"vertex_count\":3,\"indices\":[],\"deltas\":[],\"screw\":{\"pivot\":[0,0,0],\"axis\":[0,0,0],"
      "\"angle_rad\":1,\"slide\":0,\"indices\":[0],\"weights\":[1]}}");
  EXPECT_TRUE(has(t, "aus[0].sampled.screw.axis: zero vector")) << t;
  t = refusal(
      "{\"vertex_count\":3,\"indices\":[],\"deltas\":[],\"screw\":{\"pivot\":[0,0,0],\"axis\":[0,0,1],"
      "\"angle_rad\":1,\"slide\":0,\"indices\":[0],\"weights\":[1.5]}}");
  EXPECT_TRUE(has(t, "aus[0].sampled.screw.weights[0]: not in [0, 1]")) << t;
}

TEST(HeadSampled, DeformerMatchesTheNaiveEvaluation) {
  AuModel model;
  model.units_list = {SampledJaw()};
  AuUnit head;  // A head turn after the jaw: it must carry the turned jaw.
  head.au = 51;
  head.form = AuForm::Rotation;
  head.rotation.pivot << 20, 0, 0;
  head.rotation.axis << 0, 1, 0;
  head.rotation.max_angle_rad = 0.5;
  head.rotation.falloff_direction << 1, 0, 0;
  head.rotation.zero_at = 0;
  head.rotation.full_at = 10;
  model.units_list.push_back(head);
  const Positions line = Line();
  Deformer deformer(model, line);
  std::vector<float> out(3 * 40);
  for (const std::vector<double>& tau : {std::vector<double>{0, 0}, {1, 0}, {0.5, 0}, {0.3, 1}, {1, 0.7}}) {
    deformer.Apply(tau, out.data());
    Positions naive;
    DeformNaive(model, line, deformer.units(), tau, naive);
    double worst = 0;
    for (int i = 0; i < 40; ++i)
      for (int k = 0; k < 3; ++k)
        worst = std::max(worst, std::abs(out[3 * static_cast<size_t>(i) + static_cast<size_t>(k)] - naive(i, k)));
    EXPECT_LT(worst, 2e-5) << tau[0] << " " << tau[1];
  }
  // Jaw alone at 1: vertex 39 gets its delta, then turns 0.4 rad about z through (30, 0, 0) and
  // slides 0.1 along z; vertex 32 (weight 0.5) turns 0.2 rad; vertex 10 does not move.
  deformer.Apply({1, 0}, out.data());
  const Eigen::Vector3d p39 =
      Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()) * (Eigen::Vector3d(40, 4.9, 1) - Eigen::Vector3d(30, 0, 0)) +
      Eigen::Vector3d(30, 0, 0.1);
  EXPECT_NEAR(out[3 * 39 + 0], p39.x(), 1e-5);
  EXPECT_NEAR(out[3 * 39 + 1], p39.y(), 1e-5);
  EXPECT_NEAR(out[3 * 39 + 2], p39.z(), 1e-5);
  const Eigen::Vector3d p32 =
      Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitZ()) * Eigen::Vector3d(2, 3.2, 0) + Eigen::Vector3d(30, 0, 0.05);
  EXPECT_NEAR(out[3 * 32 + 0], p32.x(), 1e-5);
  EXPECT_NEAR(out[3 * 32 + 1], p32.y(), 1e-5);
  EXPECT_EQ(out[3 * 10 + 0], 10.0f);
  // UnitField gives the same displacement at tau = 1.
  const Positions field = UnitField(model.units_list[0], line, 1.0);
  EXPECT_NEAR(field(39, 0) + 39, p39.x(), 1e-9);
  EXPECT_NEAR(field(2, 1), 0.5, 1e-9);
}

TEST(HeadSampled, HeadTurnsLastEvenWithHigherAuNumbersBefore) {
  // An eye (AU61) screw and a head turn (AU51): the eye turns about its own centre first, then
  // the head carries it, whatever their order in the model.
  AuUnit eye;
  eye.au = 61;
  eye.side = Side::Left;
  eye.form = AuForm::Sampled;
  eye.sampled.vertex_count = 2;
  eye.sampled.deltas.resize(0, 3);
  eye.sampled.turn_indices = {1};
  eye.sampled.turn_weights = {1};
  eye.sampled.pivot << 0, 0, 0;
  eye.sampled.axis << 0, 1, 0;
  eye.sampled.angle_rad = kPi / 2;
  AuUnit head;
  head.au = 51;
  head.form = AuForm::Rotation;
  head.rotation.pivot << 0, 0, -10;
  head.rotation.axis << 0, 1, 0;
  head.rotation.max_angle_rad = kPi / 2;
  head.rotation.falloff_direction << 0, 1, 0;
  head.rotation.zero_at = -100;
  head.rotation.full_at = -50;
  AuModel model;
  model.units_list = {head, eye};
  Positions p(2, 3);
  p << 0, 0, 0, 0, 0, 1;
  Deformer deformer(model, p);
  std::vector<float> out(6);
  deformer.Apply({1, 1}, out.data());
  // Eye: (0,0,1) -> (1,0,0) about its centre; head: about (0,0,-10) by 90 degrees: (1,0,0) -> (10,0,-11).
  EXPECT_NEAR(out[3], 10, 1e-5);
  EXPECT_NEAR(out[5], -11, 1e-5);
}

TEST(HeadSampled, AModelMeasuredOnAnotherMeshIsRefused) {
  AuModel model;
  model.units_list = {SampledJaw()};
  std::string error;
  EXPECT_TRUE(ModelFitsMesh(model, 40, error));
  EXPECT_FALSE(ModelFitsMesh(model, 41, error));
  EXPECT_EQ(error, "AU27 is sampled on a mesh of 40 vertices, not 41");
  // The Deformer leaves such a unit out instead of reading past the mesh.
  Positions small(10, 3);
  small.setZero();
  Deformer deformer(model, small);
  std::vector<float> out(30, -1);
  deformer.Apply({1}, out.data());
  for (float x : out) EXPECT_EQ(x, 0);
}

}  // namespace
}  // namespace mien::runtime
