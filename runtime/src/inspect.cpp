#include "mien/runtime/inspect.h"

#include <algorithm>

#include "mien/runtime/deform.h"
#include "mien/runtime/forms.h"

namespace mien::runtime {

Eigen::VectorXd DensityMap(const AuUnit& unit, const Positions& vertices) {
  Eigen::VectorXd out(vertices.rows());
  if (unit.form == AuForm::Linear) {
    for (Eigen::Index i = 0; i < vertices.rows(); ++i) out(i) = EvaluateDensity(unit.phi, vertices.row(i).transpose());
    return out;
  }
  return UnitField(unit, vertices, 1.0).rowwise().norm();
}

Positions DirectionMap(const AuUnit& unit, const Positions& vertices) {
  Positions out(vertices.rows(), 3);
  if (unit.form == AuForm::Linear) {
    for (Eigen::Index i = 0; i < vertices.rows(); ++i)
      out.row(i) = EvaluateDirection(unit.psi, vertices.row(i).transpose()).transpose();
    return out;
  }
  Positions field = UnitField(unit, vertices, 1.0);
  for (Eigen::Index i = 0; i < field.rows(); ++i) {
    const double length = field.row(i).norm();
    // A motion below a nanometre in any unit has no direction worth drawing.
    out.row(i) = length > 1e-12 ? Eigen::RowVector3d(field.row(i) / length) : Eigen::RowVector3d::Zero();
  }
  return out;
}

std::vector<int> ArrowVertices(const Eigen::VectorXd& density, int max_arrows, double share) {
  std::vector<int> over;
  if (max_arrows <= 0 || density.size() == 0) return over;
  const double top = density.maxCoeff();
  if (!(top > 0)) return over;
  for (Eigen::Index i = 0; i < density.size(); ++i)
    if (density(i) > share * top) over.push_back(static_cast<int>(i));
  if (over.size() <= size_t(max_arrows)) return over;
  std::vector<int> picked;
  const size_t step = (over.size() + size_t(max_arrows) - 1) / size_t(max_arrows);
  for (size_t k = 0; k < over.size(); k += step) picked.push_back(over[k]);
  return picked;
}

}  // namespace mien::runtime
