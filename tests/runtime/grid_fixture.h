// Small synthetic faces for the runtime's unit tests: a sloped grid and a jaw that turns under it.
#pragma once

#include "mien/runtime/au_model.h"

namespace mien::runtime::testing {

// n x n vertices on [-2, 2]^2, rising in z along x (n*n by 3).
inline Positions Grid(int n = 21) {
  Positions p(n * n, 3);
  const double step = 4.0 / (n - 1);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) p.row(n * i + j) << -2 + step * i, -2 + step * j, 0.5 * step * i;
  return p;
}

// AU26 as a rotation about a pivot 2 below the grid, 0.3 rad at full intensity.
inline AuUnit GridJaw() {
  AuUnit jaw;
  jaw.au = 26;
  jaw.form = AuForm::Rotation;
  jaw.rotation.pivot << 0, 0, -2;
  jaw.rotation.max_angle_rad = 0.3;
  jaw.rotation.zero_at = 0;
  jaw.rotation.full_at = 1;
  return jaw;
}

}  // namespace mien::runtime::testing
