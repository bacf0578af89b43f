// Internal: the measured points as separate coordinate arrays, so objectives vectorise.
#pragma once

#include <Eigen/Core>

#include "mien/runtime/fit.h"

namespace mien::runtime::internal {

struct PointArrays {
  Eigen::ArrayXd x, y, z;     // Neutral positions.
  Eigen::ArrayXd dx, dy, dz;  // Measured displacements.
  Eigen::ArrayXd length;      // |displacement|.

  explicit PointArrays(const MeasuredPoints& points)
      : x(points.positions.col(0)), y(points.positions.col(1)), z(points.positions.col(2)),
        dx(points.displacements.col(0)), dy(points.displacements.col(1)), dz(points.displacements.col(2)),
        length(points.displacements.rowwise().norm()) {}
  Eigen::Index size() const { return x.size(); }
};

// sin and cos of every entry, vectorised (Eigen 3.4 vectorises double exp but not sin/cos, and
// the fits spend most of their time here). Cephes' polynomials on [-pi/4, pi/4] after a two-part
// Cody-Waite reduction: about 1e-16 relative for |x| < 1e5, far past any angle a fit reaches.
inline void SinCos(const Eigen::ArrayXd& x, Eigen::ArrayXd& s, Eigen::ArrayXd& c) {
  const double kTwoOverPi = 0.63661977236758134308, kPio2Hi = 1.5707963267948966, kPio2Lo = 6.123233995736766e-17;
  Eigen::ArrayXd k = (x * kTwoOverPi).round();
  Eigen::ArrayXd r = (x - k * kPio2Hi) - k * kPio2Lo;
  Eigen::ArrayXd z = r * r;
  Eigen::ArrayXd ps = r + r * z * (-1.66666666666666307295e-1 + z * (8.33333333332211858878e-3 + z * (-1.98412698295895385996e-4 +
                          z * (2.75573136213857245213e-6 + z * (-2.50507477628578072866e-8 + z * 1.58962301576546568060e-10)))));
  Eigen::ArrayXd pc = 1.0 - 0.5 * z + z * z * (4.16666666666665929218e-2 + z * (-1.38888888888730564116e-3 + z * (2.48015872888517045348e-5 +
                          z * (-2.75573141792967388112e-7 + z * (2.08757008419747316778e-9 + z * -1.13585365213876817300e-11)))));
  Eigen::ArrayXd q = k - 4.0 * (k * 0.25).floor();  // Quadrant 0..3.
  Eigen::ArrayXd odd = q - 2.0 * (q * 0.5).floor();
  Eigen::ArrayXd sin_sign = (q >= 2.0).select(-1.0, Eigen::ArrayXd::Ones(x.size()));
  Eigen::ArrayXd cos_sign = (q == 1.0 || q == 2.0).select(-1.0, Eigen::ArrayXd::Ones(x.size()));
  s = sin_sign * (odd == 1.0).select(pc, ps);
  c = cos_sign * (odd == 1.0).select(ps, pc);
}

// phi at every point for a packed density vector (PackDensity layout).
inline Eigen::ArrayXd DensityValues(const PointArrays& p, const double* v) {
  const double L00 = std::exp(v[4]), L10 = v[5], L11 = std::exp(v[6]), L20 = v[7], L21 = v[8], L22 = std::exp(v[9]);
  Eigen::ArrayXd d0 = p.x - v[1], d1 = p.y - v[2], d2 = p.z - v[3];
  // (v - m)^T L L^T (v - m) = |L^T (v - m)|^2.
  Eigen::ArrayXd y0 = L00 * d0 + L10 * d1 + L20 * d2;
  Eigen::ArrayXd y1 = L11 * d1 + L21 * d2;
  Eigen::ArrayXd y2 = L22 * d2;
  return v[0] * (-0.5 * (y0.square() + y1.square() + y2.square())).exp();
}

// The angles a, b of Psi at every point for a packed direction vector (PackDirection layout).
inline void DirectionAngles(const PointArrays& p, const double* v, Eigen::ArrayXd& a, Eigen::ArrayXd& b) {
  a = v[0] * p.x + v[1] * p.y + v[2] * p.z + v[6];
  b = v[3] * p.x + v[4] * p.y + v[5] * p.z + v[7];
}

}  // namespace mien::runtime::internal
