// The model made visible (mien/runtime/inspect.h): phi and Psi per vertex are the runtime's own
// evaluation, so that phi * Psi * tau, which the inspect page moves the mesh by, is the
// displacement the Deformer applies for that unit alone.
#include "mien/runtime/inspect.h"

#include <gtest/gtest.h>

#include "grid_fixture.h"
#include "mien/runtime/deform.h"
#include "mien/runtime/forms.h"
#include "mien/runtime/validate.h"

namespace mien::runtime {
namespace {

using testing::Grid;

// A linear unit whose direction turns across the grid (A is not zero) and whose density is an
// anisotropic Gaussian off the grid's centre, so that neither map is constant.
AuUnit Linear() {
  AuUnit unit;
  unit.au = 12;
  unit.side = Side::Left;
  unit.psi.A << 0.3, -0.2, 0.1, 0.15, 0.25, -0.05;
  unit.psi.c << 0.4, 0.9;
  unit.phi.eta = 0.6;
  unit.phi.m << 0.5, -0.3, 0.2;
  unit.phi.B << 2.0, 0.3, 0.0, 0.3, 1.0, 0.1, 0.0, 0.1, 1.5;
  return unit;
}

TEST(Inspect, LinearDensityAndDirectionAreTheFormsOwn) {
  const AuUnit unit = Linear();
  const Positions grid = Grid();
  const Eigen::VectorXd phi = DensityMap(unit, grid);
  const Positions psi = DirectionMap(unit, grid);
  ASSERT_EQ(phi.size(), grid.rows());
  ASSERT_EQ(psi.rows(), grid.rows());
  for (Eigen::Index i = 0; i < grid.rows(); ++i) {
    const Eigen::Vector3d v = grid.row(i).transpose();
    EXPECT_EQ(phi(i), EvaluateDensity(unit.phi, v)) << i;
    EXPECT_EQ(Eigen::Vector3d(psi.row(i).transpose()), EvaluateDirection(unit.psi, v)) << i;
    EXPECT_NEAR(psi.row(i).norm(), 1.0, 1e-12) << i;
  }
  // Not constant: the heat map and the arrows show something.
  EXPECT_GT(phi.maxCoeff(), 10 * phi.minCoeff());
  EXPECT_LT(psi.col(0).minCoeff(), psi.col(0).maxCoeff() - 0.1);
}

// What the page draws at the slider (phi * Psi * tau) is what the Deformer applies for the unit
// alone, at every intensity: float storage (1e-7 relative) and the Deformer's 1e-4 truncation of
// the field's maximum (0.6 here) bound the difference.
TEST(Inspect, PhiTimesPsiTimesTauIsTheDeformersDisplacement) {
  AuModel model;
  model.units_list = {Linear(), testing::GridJaw()};
  const Positions grid = Grid();
  Deformer deformer(model, grid);
  const int k = deformer.IndexOf(12, Side::Left);
  ASSERT_GE(k, 0);
  const AuUnit& unit = *deformer.units()[size_t(k)];
  const Eigen::VectorXd phi = DensityMap(unit, grid);
  const Positions psi = DirectionMap(unit, grid);
  std::vector<float> out(size_t(grid.size()));
  for (double tau : {0.0, 0.25, 0.6, 1.0}) {
    std::vector<double> taus(deformer.units().size(), 0.0);
    taus[size_t(k)] = tau;
    deformer.Apply(taus, out.data());
    const Positions field = UnitField(unit, grid, tau);
    double worst = 0, worst_field = 0;
    for (Eigen::Index i = 0; i < grid.rows(); ++i)
      for (int c = 0; c < 3; ++c) {
        const double drawn = phi(i) * psi(i, c) * tau;
        worst = std::max(worst, std::abs(drawn - (out[size_t(3 * i + c)] - grid(i, c))));
        worst_field = std::max(worst_field, std::abs(drawn - field(i, c)));
      }
    EXPECT_LT(worst, 1e-4) << "tau " << tau;
    EXPECT_LT(worst_field, 1e-12) << "tau " << tau;
  }
}

// A turning unit has no density: the maps are the length and direction of its displacement at
// tau = 1, so their product is that displacement, and a vertex that does not move has no arrow.
TEST(Inspect, TurningUnitsMapTheirDisplacementAtFullIntensity) {
  const AuUnit jaw = testing::GridJaw();
  const Positions grid = Grid();
  const Positions field = UnitField(jaw, grid, 1.0);
  const Eigen::VectorXd phi = DensityMap(jaw, grid);
  const Positions psi = DirectionMap(jaw, grid);
  int still = 0;
  for (Eigen::Index i = 0; i < grid.rows(); ++i) {
    EXPECT_NEAR((phi(i) * psi.row(i) - field.row(i)).norm(), 0.0, 1e-12) << i;
    if (field.row(i).norm() == 0) {
      ++still;
      EXPECT_EQ(psi.row(i).norm(), 0.0) << i;
    }
  }
  // The weight is 0 below projection 0 on -y: the top half of the grid does not move.
  EXPECT_GT(still, 100);
  EXPECT_GT(phi.maxCoeff(), 0.1);
}

TEST(Inspect, ArrowsAreBoundedSpreadAndWhereTheDensityIs) {
  const Positions grid = Grid(61);  // 3,721 vertices.
  const Eigen::VectorXd phi = DensityMap(Linear(), grid);
  const std::vector<int> all = ArrowVertices(phi, 100000, 0.05);
  const std::vector<int> some = ArrowVertices(phi, 50, 0.05);
  ASSERT_GT(all.size(), 200u);
  ASSERT_LE(some.size(), 50u);
  EXPECT_GE(some.size(), 40u);  // Every k-th of the qualifying, k = ceil(n / 50).
  for (size_t j = 0; j < some.size(); ++j) {
    EXPECT_GT(phi(some[j]), 0.05 * phi.maxCoeff());
    if (j) EXPECT_LT(some[j - 1], some[j]);
  }
  // Spread over the qualifying vertices, not bunched at the start.
  EXPECT_GT(some.back(), all[all.size() * 9 / 10]);
  EXPECT_TRUE(ArrowVertices(phi, 0).empty());
  EXPECT_TRUE(ArrowVertices(Eigen::VectorXd::Zero(10), 10).empty());
}

// The per-vertex error map is the error validate scores: its mean and largest over the scored
// vertices are ValidateUnit's mean_error and max_error.
TEST(Inspect, VertexErrorsAreWhatValidateScores) {
  const AuUnit unit = Linear();
  const Positions grid = Grid();
  Positions truth = UnitDisplacements(unit, grid, 1.0);
  for (Eigen::Index i = 0; i < truth.rows(); ++i) truth(i, 2) += 0.01 * std::sin(double(i));
  const Eigen::VectorXd errors = VertexErrors(unit, grid, truth);
  ASSERT_EQ(errors.size(), grid.rows());
  for (Eigen::Index i = 0; i < grid.rows(); ++i) EXPECT_NEAR(errors(i), 0.01 * std::abs(std::sin(double(i))), 1e-12);
  ValidationOptions options;
  options.threshold = 0;  // Every vertex scored.
  const ValidationRow row = ValidateUnit(unit, grid, truth, options);
  EXPECT_EQ(row.scored, grid.rows());
  EXPECT_DOUBLE_EQ(row.max_error, errors.maxCoeff());
  EXPECT_NEAR(row.mean_error, errors.mean(), 1e-15);
}

}  // namespace
}  // namespace mien::runtime
