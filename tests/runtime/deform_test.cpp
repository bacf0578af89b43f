#include "mien/runtime/deform.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "grid_fixture.h"
#include "mien/runtime/forms.h"

namespace mien::runtime {
namespace {

using testing::Grid;

AuModel TwoUnits() {
  AuModel model;
  AuUnit up;
  up.au = 1;
  up.side = Side::Left;
  up.psi.c << 0, M_PI / 2;
  up.phi.eta = 0.5;
  up.phi.m << 0, 1, 0;
  up.phi.B = Eigen::Matrix3d::Identity();
  AuUnit jaw = testing::GridJaw();
  AuUnit side;
  side.au = 12;
  side.side = Side::Right;
  side.psi.c << 0, 0;  // Along +x.
  side.phi.eta = 0.2;
  side.phi.m << -1, -1, 0;
  side.phi.B = 4 * Eigen::Matrix3d::Identity();
  model.units_list = {up, jaw, side};
  return model;
}

TEST(Deform, MatchesTheNaiveEvaluation) {
  AuModel model = TwoUnits();
  Positions grid = Grid();
  Deformer deformer(model, grid);
  ASSERT_EQ(deformer.units().size(), 3u);
  std::vector<float> out(3 * grid.rows());
  for (const std::vector<double>& tau : {std::vector<double>{0, 0, 0}, {1, 0, 0}, {0.5, 1, 0.25}, {0, 0.7, 1}}) {
    deformer.Apply(tau, out.data());
    Positions naive;
    DeformNaive(model, grid, deformer.units(), tau, naive);
    double worst = 0;
    for (Eigen::Index i = 0; i < grid.rows(); ++i)
      for (int k = 0; k < 3; ++k) worst = std::max(worst, std::abs(out[3 * i + k] - naive(i, k)));
    // Float storage (1e-7 relative of ~3 units) plus the 1e-4 truncation of 0.5 at most.
    EXPECT_LT(worst, 1e-4) << tau[0] << " " << tau[1] << " " << tau[2];
  }
}

// Apply works block by block (16,384 vertices): fields that start, end or lie inside a block, and
// rotations crossing blocks, give the same positions as the naive evaluation on a 25,921-vertex grid.
TEST(Deform, MatchesTheNaiveEvaluationAcrossBlocks) {
  AuModel model = TwoUnits();
  Positions grid = Grid(161);
  Deformer deformer(model, grid);
  std::vector<float> out(3 * grid.rows());
  const std::vector<double> tau = {0.8, 0.6, 1};
  deformer.Apply(tau, out.data());
  Positions naive;
  DeformNaive(model, grid, deformer.units(), tau, naive);
  double worst = 0;
  for (Eigen::Index i = 0; i < grid.rows(); ++i)
    for (int k = 0; k < 3; ++k) worst = std::max(worst, std::abs(out[3 * i + k] - naive(i, k)));
  EXPECT_LT(worst, 1e-4);                            // As above: float storage plus truncation.
  EXPECT_GT(deformer.stored_products(), 2 * 16384);  // The fields cross the block boundary.
}

TEST(Deform, LinearUnitsAddAndRotationComesAfter) {
  AuModel model = TwoUnits();
  Positions v(1, 3);
  v << 0, 1, 0;  // phi_up = 0.5 here; above the jaw's step (weight 0).
  Deformer deformer(model, v);
  std::vector<float> out(3);
  deformer.Apply({1, 1, 0}, out.data());
  EXPECT_NEAR(out[1], 1.5, 1e-6);  // Only the linear unit moves it.
  Positions w(1, 3);
  w << 0, -1, -2;  // On the pivot line's level below: full rotation of the displaced point.
  Deformer d2(model, w);
  d2.Apply({1, 1, 0}, out.data());
  Eigen::Vector3d moved = w.row(0).transpose() + EvaluateDirection(model.units_list[0].psi, w.row(0).transpose()) *
                                                     EvaluateDensity(model.units_list[0].phi, w.row(0).transpose());
  Eigen::Vector3d expected = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()) * (moved - Eigen::Vector3d(0, 0, -2)) +
                             Eigen::Vector3d(0, 0, -2);
  EXPECT_NEAR(out[1], expected.y(), 1e-5);
  EXPECT_NEAR(out[2], expected.z(), 1e-5);
}

TEST(Deform, TruncatesFieldsToWhereTheyMatter) {
  AuModel model = TwoUnits();
  Positions grid = Grid();
  Deformer deformer(model, grid);
  // The narrow AU12_R field (B = 4 I) covers far fewer vertices than the whole mesh.
  EXPECT_LT(deformer.stored_products(), 3 * grid.rows());
  EXPECT_EQ(deformer.IndexOf(12, Side::Right), 2);
  EXPECT_EQ(deformer.IndexOf(12, Side::Left), -1);
}

}  // namespace
}  // namespace mien::runtime
