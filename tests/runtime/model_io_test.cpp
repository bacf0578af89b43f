#include "mien/runtime/model_io.h"

#include <gtest/gtest.h>

#include "model_test_util.h"
#include "test_util.h"

namespace mien::runtime {
namespace {

using testing::ParseModelText;

AuModel Sample() {
  AuModel model;
  AuUnit a;
  a.au = 12;
  a.side = Side::Right;
  a.psi.A << 0.1, 0.2, 0.3, -0.4, 0.5, -0.6;
  a.psi.c << 0.7, -0.8;
  a.phi.eta = 0.9;
  a.phi.m << 1, 2, 3;
  a.phi.B << 2, 0.5, 0, 0.5, 1, 0.1, 0, 0.1, 3;
  a.fit.method = "two-step-nelder-mead";
  a.fit.points = "top300+random300 of vertices 0-9408, seed 1";
  a.fit.point_count = 600;
  a.fit.mean_error = 0.0123;
  AuUnit b;
  b.au = 26;
  b.form = AuForm::Rotation;
  b.rotation.pivot << 0, 1, -5;
  b.rotation.max_angle_rad = 0.3;
  b.rotation.zero_at = -1;
  b.rotation.full_at = 2;
  b.rotation.has_region = true;
  b.rotation.region.eta = 2;
  b.rotation.region.m << 0, -3, 1;
  model.units_list = {a, b};
  return model;
}

TEST(ModelIo, RoundTrip) {
  AuModel model = Sample();
  auto p = ParseModelText(ModelToJson(model));
  ASSERT_TRUE(p->model) << p->text();
  ASSERT_EQ(p->model->units_list.size(), 2u);
  const AuUnit& a = p->model->units_list[0];
  EXPECT_EQ(a.side, Side::Right);
  EXPECT_EQ(a.psi.A, model.units_list[0].psi.A);
  EXPECT_EQ(a.phi.B, model.units_list[0].phi.B);
  EXPECT_EQ(a.fit.points, model.units_list[0].fit.points);
  const AuUnit& b = p->model->units_list[1];
  EXPECT_EQ(b.form, AuForm::Rotation);
  EXPECT_EQ(b.rotation.pivot, model.units_list[1].rotation.pivot);
  EXPECT_TRUE(b.rotation.has_region);
  EXPECT_EQ(b.rotation.region.m, model.units_list[1].rotation.region.m);
  EXPECT_EQ(ModelToJson(*p->model), ModelToJson(model));
}

TEST(ModelIo, RejectsBadMembersByPath) {
  std::string json = ModelToJson(Sample());
  std::string bad_b = json;
  bad_b.replace(bad_b.find("2.0,"), 4, "-2.0,");  // B(0,0) < 0: not positive definite.
  EXPECT_FALSE(ParseModelText(bad_b)->model);
  EXPECT_NE(ParseModelText(bad_b)->text().find("aus[0].phi.B: not positive definite"), std::string::npos)
      << ParseModelText(bad_b)->text();
  std::string nan = json;
  nan.replace(nan.find("\"eta\": 0.9"), 10, "\"eta\": null");
  EXPECT_NE(ParseModelText(nan)->text().find("aus[0].phi.eta: not a number"), std::string::npos)
      << ParseModelText(nan)->text();
  EXPECT_NE(ParseModelText("{\"format\":\"mien-au-model\",\"version\":3,\"aus\":[]}")
                ->text()
                .find("this build reads versions 1 to 2"),
            std::string::npos);
  EXPECT_NE(ParseModelText("{\"format\":\"mien-au-model\",\"format\":\"x\"}")->text().find("duplicate key \"format\""),
            std::string::npos);
  std::string twice =
      "{\"format\":\"mien-au-model\",\"version\":1,\"aus\":[" +
      std::string(
          "{\"au\":26,\"side\":\"\",\"form\":\"rotation\",\"rotation\":{\"pivot\":[0,0,0],\"axis\":[1,0,0],"
          "\"max_angle_rad\":0.1,\"falloff_direction\":[0,-1,0],\"full_at\":1,\"zero_at\":0}}");
  EXPECT_NE(
      ParseModelText(twice + "," + twice.substr(twice.find('[') + 1) + "]}")->text().find("aus[1]: AU26 appears twice"),
      std::string::npos)
      << ParseModelText(twice + "," + twice.substr(twice.find('[') + 1) + "]}")->text();
}

TEST(ModelIo, SyntaxErrorHasLineAndColumn) {
  auto p = ParseModelText("{\n  \"format\": \"mien-au-model\",\n  \"version\": 1,,\n}");
  EXPECT_FALSE(p->model);
  EXPECT_EQ(p->text().substr(0, 10), "m.json:3:1");
}

}  // namespace
}  // namespace mien::runtime
