#include "mien/runtime/align.h"

#include <Eigen/Geometry>
#include <Eigen/SVD>

namespace mien::runtime {

Similarity Similarity::Inverse() const {
  Similarity inv;
  inv.scale = 1.0 / scale;
  inv.rotation = rotation.transpose();
  inv.translation = -(inv.scale * (inv.rotation * translation));
  return inv;
}

bool AlignSimilarity(const Positions& from, const Positions& to, Similarity& result) {
  if (from.rows() < 3 || from.rows() != to.rows() || !from.allFinite() || !to.allFinite()) return false;
  // Collinear (or coincident) landmarks leave a rotation about their line undetermined.
  Eigen::MatrixXd centred = from.rowwise() - from.colwise().mean();
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(centred);
  Eigen::Vector3d sv = svd.singularValues();
  if (!(sv(0) > 0) || sv(1) <= 1e-9 * sv(0)) return false;
  Eigen::Matrix3Xd src = from.transpose(), dst = to.transpose();
  Eigen::Matrix4d T = Eigen::umeyama(src, dst, true);
  Eigen::Matrix3d sR = T.topLeftCorner<3, 3>();
  result.scale = std::cbrt(sR.determinant());
  if (!(result.scale > 0)) return false;
  result.rotation = sR / result.scale;
  result.translation = T.topRightCorner<3, 1>();
  return true;
}

Positions Transform(const Similarity& s, const Positions& points) {
  Positions out = (points * (s.scale * s.rotation).transpose()).rowwise() + s.translation.transpose();
  return out;
}

}  // namespace mien::runtime
