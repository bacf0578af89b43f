#include "mien/runtime/align.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

namespace mien::runtime {
namespace {

TEST(Align, RecoversAKnownSimilarity) {
  Positions from(5, 3);
  from << 0, 0, 0, 1, 0, 0, 0, 2, 0, 0, 0, 3, 1, 1, 1;
  Similarity truth;
  truth.scale = 0.1;  // mm -> cm, say.
  truth.rotation = Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  truth.translation << 5, -2, 1;
  Positions to = Transform(truth, from);
  Similarity found;
  ASSERT_TRUE(AlignSimilarity(from, to, found));
  EXPECT_NEAR(found.scale, 0.1, 1e-12);
  EXPECT_TRUE(found.rotation.isApprox(truth.rotation, 1e-12));
  EXPECT_TRUE(found.translation.isApprox(truth.translation, 1e-12));
  Positions back = Transform(found.Inverse(), to);
  EXPECT_TRUE(back.isApprox(from, 1e-12));
}

TEST(Align, RefusesDegenerateLandmarks) {
  Positions line(3, 3);
  line << 0, 0, 0, 1, 1, 1, 2, 2, 2;
  Similarity s;
  EXPECT_FALSE(AlignSimilarity(line, line, s));
  EXPECT_FALSE(AlignSimilarity(line.topRows(2), line.topRows(2), s));
}

}  // namespace
}  // namespace mien::runtime
