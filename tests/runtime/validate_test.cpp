#include "mien/runtime/validate.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace mien::runtime {
namespace {

// A unit that moves every point by (0, 1, 0) * exp(-|v|^2 / 2): exactly 1 at the origin.
AuUnit UpUnit() {
  AuUnit u;
  u.au = 12;
  u.side = Side::Left;
  u.psi.c << 0, M_PI / 2;
  u.phi.eta = 1;
  u.phi.B = Eigen::Matrix3d::Identity();
  return u;
}

TEST(Validate, HandMadeCase) {
  // Four points: at the origin the model gives (0,1,0); far away (0,0,0).
  Positions points(4, 3);
  points << 0, 0, 0,  //
      100, 0, 0,      //
      200, 0, 0,      //
      300, 0, 0;
  Positions truth(4, 3);
  truth << 0, 2, 0,  // True movement 2, modelled 1: error 1.
      0, 0.5, 0,     // True 0.5 > 5% of 2, modelled 0: error 0.5.
      0, 0.05, 0,    // True 0.05 < 0.1 = 5% of 2: not scored.
      0, 0, 0;       // Not scored.
  ValidationOptions options;
  ValidationRow row = ValidateUnit(UpUnit(), points, truth, options);
  EXPECT_EQ(row.scored, 2);
  EXPECT_DOUBLE_EQ(row.max_movement, 2.0);
  EXPECT_DOUBLE_EQ(row.mean_error, 0.75);
  EXPECT_DOUBLE_EQ(row.mean_movement, 1.25);
  EXPECT_DOUBLE_EQ(row.max_error, 1.0);
  EXPECT_DOUBLE_EQ(row.mean_ratio, 0.375);
  EXPECT_DOUBLE_EQ(row.max_ratio, 0.5);
  EXPECT_EQ(row.form, "linear");
}

TEST(Validate, ModelledMovementAlsoCounts) {
  Positions points(2, 3);
  points << 0, 0, 0, 100, 0, 0;
  Positions truth(2, 3);
  truth << 0, 0, 0,  // Does not move but the model moves it by 1: scored, error 1.
      0, 4, 0;       // Max movement 4, model 0: error 4.
  ValidationRow row = ValidateUnit(UpUnit(), points, truth, {});
  EXPECT_EQ(row.scored, 2);
  EXPECT_DOUBLE_EQ(row.mean_error, 2.5);
  EXPECT_DOUBLE_EQ(row.mean_movement, 2.0);
}

TEST(Validate, SummaryTableCsvJson) {
  std::vector<ValidationRow> rows(3);
  rows[0].name = "a";
  rows[0].mean_ratio = 0.1;
  rows[0].max_ratio = 0.3;
  rows[1].name = "b";
  rows[1].mean_ratio = 0.2;
  rows[1].max_ratio = 0.5;
  rows[2].name = "c";
  rows[2].mean_ratio = 0.15;
  rows[2].max_ratio = 0.4;
  ValidationSummary s = Summarize(rows);
  EXPECT_DOUBLE_EQ(s.median_mean_ratio, 0.15);
  EXPECT_DOUBLE_EQ(s.min_mean_ratio, 0.1);
  EXPECT_DOUBLE_EQ(s.max_max_ratio, 0.5);
  EXPECT_EQ(SummaryLine(s, 0).substr(0, 64), "mean error / max movement: median 0.150 (0.100 to 0.200); max er");
  std::string csv = ValidationCsv(rows, 10);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "unit,au,side,form,method,scored,mean_error,mean_movement,max_movement,max_error,"
            "mean_error_over_max_movement,max_error_over_max_movement,mean_error_mm,mean_movement_mm,max_movement_mm,"
            "max_error_mm");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4);
  auto json = nlohmann::json::parse(ValidationJson(rows, {}, "vertices 0-3"));
  EXPECT_EQ(json["format"], "mien-validation");
  EXPECT_EQ(json["rows"].size(), 3u);
  EXPECT_DOUBLE_EQ(json["summary"]["median_mean_ratio"].get<double>(), 0.15);
  EXPECT_NE(FormatValidationTable(rows, 10).find("err mm"), std::string::npos);
}

}  // namespace
}  // namespace mien::runtime
