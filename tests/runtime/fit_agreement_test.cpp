// Writer/reader agreement (issue 13): every unit the fitter produces is written by the model
// writer, read back by the model reader, keeps the stated bounds (FitBounds), validates and
// renders. Inputs: every ICT-FaceKit shape (41), every MakeHuman expression unit (34, the
// bilateral ones included) and synthetic symmetric, flat, tiny, huge, one-vertex and uniform
// displacements.
//
// Run time: each real shape is fitted to 300 points (its 150 largest movements plus 150 random
// vertices of the face or skin range), half of what `mien fit` uses by default, so the whole
// file takes well under a minute on one core; the bounds and the read-back do not depend on the
// number of points.
#include <cmath>
#include <fstream>
#include <sstream>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "mien/runtime/au_targets.h"
#include "mien/runtime/deform.h"
#include "mien/runtime/fit.h"
#include "mien/runtime/forms.h"
#include "mien/runtime/model_io.h"
#include "mien/runtime/validate.h"
#include "support/sanitizer.h"
#include "test_util.h"

namespace mien::runtime {
namespace {

PointSelection Subset(int begin, int end) {
  PointSelection s;
  s.top = 150;
  s.random = 150;
  s.begin = begin;
  s.end = end;
  return s;
}

// Fits (au, side) to `points`, writes the unit as a one-unit model, reads it back and checks the
// bounds, the validation figures and a render of `neutral` (#V by 3) at tau = 1 against
// `displacement` (#V by 3, the truth on `neutral`).
void ExpectWrittenUnitLoadsAndRenders(const std::string& name, int au, Side side, const MeasuredPoints& points,
                                      const Positions& neutral, const Positions& displacement,
                                      FitMethod method = FitMethod::LeastSquares) {
  SCOPED_TRACE(name);
  FitOptions options;
  options.method = method;
  FitReport report = AuFitter(options).Fit(au, side, points);
  ASSERT_TRUE(report.ok) << report.failure;
  AuModel model;
  model.units_list.push_back(report.chosen);
  SourceManager sources;
  Diagnostics diagnostics(sources);
  std::optional<AuModel> back = ParseModel(name + ".json", ModelToJson(model), sources, diagnostics);
  ASSERT_TRUE(back) << testing::Text(diagnostics);
  ASSERT_EQ(back->units_list.size(), 1u);
  const AuUnit& unit = back->units_list[0];
  EXPECT_EQ(UnitProblem(unit), "");

  // The stated bounds, up to the writer's 17 significant digits.
  std::string why;
  std::optional<FitBounds> bounds = MakeFitBounds(points, why);
  ASSERT_TRUE(bounds) << why;
  const double slack = 1e-12 * bounds->scale;
  auto expect_density = [&](const Density& phi, bool peak) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_GE(phi.m(k), bounds->lo(k) - slack) << "m" << k;
      EXPECT_LE(phi.m(k), bounds->hi(k) + slack) << "m" << k;
    }
    if (peak) {
      EXPECT_GE(phi.eta, 0);
      EXPECT_LE(phi.eta, bounds->eta_max * (1 + 1e-12));
    }
    Eigen::Vector3d values = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(phi.B).eigenvalues();
    EXPECT_GE(values.minCoeff(), bounds->min_eigenvalue() * (1 - 1e-6)) << phi.B;
    EXPECT_LE(values.maxCoeff(), bounds->max_eigenvalue() * (1 + 1e-6)) << phi.B;
  };
  if (unit.form == AuForm::Linear) expect_density(unit.phi, true);
  if (unit.form == AuForm::Rotation && unit.rotation.has_region) expect_density(unit.rotation.region, false);

  // Validates: finite figures; and the fit beats leaving the face still on its own points (the
  // zero field's mean error is the mean measured movement).
  ValidationRow row = ValidateUnit(unit, neutral, displacement, {});
  EXPECT_TRUE(std::isfinite(row.mean_error) && std::isfinite(row.max_error)) << row.mean_error;
  EXPECT_LE(MeanFitError(unit, points), points.displacements.rowwise().norm().mean() * (1 + 1e-9));

  // Renders: the deformer's frame is finite and is the unit's field (float precision).
  Deformer deformer(*back, neutral);
  std::vector<float> out(static_cast<size_t>(3 * neutral.rows()));
  deformer.Apply({1.0}, out.data());
  Positions field = UnitField(unit, neutral, 1.0);
  const double size = std::max(1.0, neutral.cwiseAbs().maxCoeff());
  double worst = 0;
  for (Eigen::Index i = 0; i < neutral.rows(); ++i)
    for (int k = 0; k < 3; ++k) {
      const float v = out[static_cast<size_t>(3 * i + k)];
      ASSERT_TRUE(std::isfinite(v)) << "vertex " << i;
      worst = std::max(worst, std::abs(v - (neutral(i, k) + field(i, k))));
    }
  // float rounding of the positions, plus the deformer's truncation (1e-4 of the largest movement).
  const double largest = field.rowwise().norm().maxCoeff();
  EXPECT_LE(worst, 1e-6 * size + 2e-4 * largest);
}

TEST(FitAgreement, EveryIctShape) {
  const std::string data = testing::SharedData();
  if (data.empty()) GTEST_SKIP() << "no shared data (set MIEN_SHARED_DATA to the folder with ict-facekit/)";
  const std::string dir = data + "/ict-facekit";
  std::vector<TargetSpec> specs;
  std::string error;
  ASSERT_TRUE(IctTargetSpecs(dir, "all", specs, error)) << error;
  // "all" is the shapes with a FACS AU; the others (no AU in the upstream table) are fitted too,
  // under a placeholder AU1 (the linear form, as auto picks for them).
  for (const auto& entry : std::filesystem::directory_iterator(dir + "/expressions")) {
    std::string stem = entry.path().filename().string();
    stem = stem.substr(0, stem.find('.'));
    if (FindIctShape(stem)) continue;
    TargetSpec spec;
    spec.au = 1;
    spec.path = entry.path().string();
    spec.name = stem;
    specs.push_back(spec);
  }
  ASSERT_EQ(specs.size(), 41u);
  specs = test::SanitizerSample(specs, 4);  // Each shape is the same code under the sanitizers.
  SourceManager sources;
  Diagnostics diagnostics(sources);
  AuInputs inputs;
  ASSERT_TRUE(LoadAuInputs(IctNeutralPath(dir), specs, sources, diagnostics, inputs)) << testing::Text(diagnostics);
  for (const AuTarget& t : inputs.targets) {
    MeasuredPoints points = SelectPoints(inputs.neutral.vertices, t.displacement, Subset(kIctFaceBegin, kIctFaceEnd));
    ExpectWrittenUnitLoadsAndRenders("ict " + t.spec.name, t.spec.au, t.spec.side, points, inputs.neutral.vertices,
                                     t.displacement);
  }
}

// The first whole number in "15 (or 16)", "1+2", "43 (45 if animated)"; 0 for "none".
int LeadingAu(const std::string& text) {
  size_t i = text.find_first_of("0123456789");
  return i == std::string::npos ? 0 : std::stoi(text.substr(i));
}

TEST(FitAgreement, EveryMakeHumanUnitBilateralIncluded) {
  const std::string data = testing::SharedData();
  const std::string dir = data + "/makehuman-expression-units";
  if (data.empty() || !std::filesystem::exists(dir + "/base.obj"))
    GTEST_SKIP() << "no shared data (set MIEN_SHARED_DATA to the folder with makehuman-expression-units/)";
  // The folder's (inferred) table gives each target's side and nearest AU, which picks the form.
  std::ifstream table(dir + "/au_mapping_INFERRED.csv");
  std::vector<TargetSpec> specs;
  std::string line;
  int bilateral = 0;
  while (std::getline(table, line)) {
    if (line.empty() || line[0] == '#' || line.rfind("target,", 0) == 0) continue;
    std::stringstream fields(line);
    std::string file, side, au;
    std::getline(fields, file, ',');
    std::getline(fields, side, ',');
    std::getline(fields, au, ',');
    TargetSpec spec;
    spec.path = dir + "/targets/" + file;
    spec.name = file;
    spec.au = std::max(1, LeadingAu(au));
    spec.side = side == "left" ? Side::Left : side == "right" ? Side::Right : Side::None;
    bilateral += spec.side == Side::None;
    specs.push_back(spec);
  }
  ASSERT_EQ(specs.size(), 34u);
  EXPECT_EQ(bilateral, 16);
  specs = test::SanitizerSample(specs, 4);
  SourceManager sources;
  Diagnostics diagnostics(sources);
  AuInputs inputs;
  ASSERT_TRUE(LoadAuInputs(dir + "/base.obj", specs, sources, diagnostics, inputs)) << testing::Text(diagnostics);
  for (const AuTarget& t : inputs.targets) {
    // Skin is vertices 0..13379 (the rest is helper geometry).
    MeasuredPoints points = SelectPoints(inputs.neutral.vertices, t.displacement, Subset(0, 13379));
    ExpectWrittenUnitLoadsAndRenders("makehuman " + t.spec.name, t.spec.au, t.spec.side, points,
                                     inputs.neutral.vertices, t.displacement);
  }
}

// A curved 25 x 25 sheet, `size` across (a face-like surface), or flat (z = 0) when asked.
Positions Sheet(double size, bool flat) {
  Positions sheet(25 * 25, 3);
  for (int i = 0; i < 25; ++i)
    for (int j = 0; j < 25; ++j) {
      double x = size * (-0.5 + i / 24.0), y = size * (-0.5 + j / 24.0);
      sheet.row(25 * i + j) << x, y, flat ? 0.0 : -0.5 * (x * x + y * y) / size;
    }
  return sheet;
}

// Gaussian bumps of peak `peak` moving along `direction` at `centres` (sigma `sigma`).
Positions Bumps(const Positions& at, const std::vector<Eigen::Vector3d>& centres, double sigma, double peak,
                const Eigen::Vector3d& direction) {
  Positions d = Positions::Zero(at.rows(), 3);
  for (Eigen::Index i = 0; i < at.rows(); ++i)
    for (const Eigen::Vector3d& c : centres)
      d.row(i) +=
          peak * std::exp(-0.5 * (at.row(i).transpose() - c).squaredNorm() / (sigma * sigma)) * direction.transpose();
  return d;
}

void ExpectSynthetic(const std::string& name, const Positions& sheet, const Positions& displacement) {
  PointSelection all;
  all.kind = PointSelection::Kind::All;
  MeasuredPoints points = SelectPoints(sheet, displacement, all);
  for (FitMethod method : {FitMethod::LeastSquares, FitMethod::Paper})
    ExpectWrittenUnitLoadsAndRenders(name + (method == FitMethod::Paper ? " (paper)" : ""), 12, Side::None, points,
                                     sheet, displacement, method);
}

TEST(FitAgreement, SyntheticDisplacements) {
  const Eigen::Vector3d up = Eigen::Vector3d::UnitY(), out = Eigen::Vector3d::UnitZ();
  const Positions sheet = Sheet(8, false), flat = Sheet(8, true), huge = Sheet(8e6, false);
  // Symmetric: two mirrored bumps (a bilateral unit), which one Gaussian can only straddle.
  ExpectSynthetic("symmetric", sheet, Bumps(sheet, {{-2, 0, 0}, {2, 0, 0}}, 0.8, 0.5, up));
  // Flat: coplanar points, so B's normal component is unobservable (its width hits the bound).
  ExpectSynthetic("flat", flat, Bumps(flat, {{0.5, -0.5, 0}}, 1.0, 0.3, out));
  ExpectSynthetic("tiny", sheet, Bumps(sheet, {{0.5, -0.5, -0.1}}, 1.0, 1e-9, up));
  ExpectSynthetic("huge", huge, Bumps(huge, {{5e5, -5e5, -1e5}}, 1e6, 3e5, up));
  Positions one = Positions::Zero(sheet.rows(), 3);
  one.row(25 * 12 + 12) << 0, 0, 0.5;  // The centre vertex alone.
  ExpectSynthetic("one-vertex", sheet, one);
  // Every vertex moves the same: the Gaussian would widen without end; held at kMaxWidth.
  Positions uniform(sheet.rows(), 3);
  uniform.rowwise() = Eigen::RowVector3d(0, 0.2, 0);
  ExpectSynthetic("uniform", sheet, uniform);
}

TEST(FitAgreement, HeldBoundsAreNamed) {
  const Positions sheet = Sheet(8, false);
  PointSelection all;
  all.kind = PointSelection::Kind::All;
  Positions uniform(sheet.rows(), 3);
  uniform.rowwise() = Eigen::RowVector3d(0, 0.2, 0);
  FitReport report = AuFitter().Fit(12, Side::None, SelectPoints(sheet, uniform, all));
  ASSERT_TRUE(report.ok) << report.failure;
  // The width is held (m, unobservable under a uniform field, may be held too).
  EXPECT_NE(std::find(report.held.begin(), report.held.end(), "B"), report.held.end());
  // A localised bump well inside the sheet holds nothing.
  FitReport bump = AuFitter().Fit(
      12, Side::None, SelectPoints(sheet, Bumps(sheet, {{0.5, -0.5, -0.1}}, 1.0, 0.3, Eigen::Vector3d::UnitY()), all));
  ASSERT_TRUE(bump.ok);
  EXPECT_TRUE(bump.held.empty()) << bump.held.front();
}

TEST(FitAgreement, UnfittableUnitsAreReportedNotWritten) {
  MeasuredPoints points;
  points.positions = Positions::Constant(4, 3, 1e200);
  points.positions(0, 0) = 0;
  points.displacements = Positions::Constant(4, 3, 1.0);
  FitReport report = AuFitter().Fit(12, Side::None, points);
  EXPECT_FALSE(report.ok);
  EXPECT_EQ(report.failure, "a measured coordinate or movement is not finite or beyond 1e+100 model units");
  MeasuredPoints none;
  EXPECT_EQ(AuFitter().Fit(12, Side::None, none).failure, "no measured point");
}

}  // namespace
}  // namespace mien::runtime
