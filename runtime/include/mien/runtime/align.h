// Similarity alignment from landmark correspondences, for meshes in another frame than the model.
#pragma once

#include <Eigen/Core>

#include "mien/runtime/mesh.h"

namespace mien::runtime {

// x -> scale * rotation * x + translation.
struct Similarity {
  double scale = 1;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();

  Eigen::Vector3d Apply(const Eigen::Vector3d& x) const { return scale * (rotation * x) + translation; }
  Similarity Inverse() const;
};

// The least-squares similarity (Umeyama 1991) taking `from` (#N by 3, N >= 3, not collinear) onto
// `to` (#N by 3). Returns false if the points are degenerate.
bool AlignSimilarity(const Positions& from, const Positions& to, Similarity& result);

// Each row of `points` (#P by 3) transformed.
Positions Transform(const Similarity& similarity, const Positions& points);

}  // namespace mien::runtime
