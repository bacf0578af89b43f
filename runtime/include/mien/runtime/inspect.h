// One unit of a model made visible (`mien preview --inspect`, docs/preview-bundle.md "inspect"):
// the density and the direction field of the paper's linear form per vertex, so that a page can
// draw phi as a heat map and Psi as arrows, and move the mesh by phi * Psi * tau itself.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "mien/runtime/au_model.h"
#include "mien/runtime/mesh.h"

namespace mien::runtime {

// The density of `unit` at each of `vertices` (#V by 3 neutral positions): #V values, >= 0.
// Linear form: phi(v) of form (5). The turning and sampled forms carry no density; for them it is
// the length of the unit's displacement at tau = 1 (UnitField), so that DensityMap * DirectionMap
// is that displacement.
Eigen::VectorXd DensityMap(const AuUnit& unit, const Positions& vertices);

// The direction of `unit` at each of `vertices`: #V by 3 unit vectors (or zero rows). Linear
// form: Psi(v) of form (3). Other forms: the direction of UnitField at tau = 1, zero where a vertex
// does not move. So for the linear form DensityMap(v) * DirectionMap(v) * tau is the displacement
// the runtime applies at any tau; for the others it is exact at tau = 1 and the chord of the
// motion in between (as the page's morph targets are).
Positions DirectionMap(const AuUnit& unit, const Positions& vertices);

// At most `max_arrows` indices into `density` (increasing) where to draw the direction: the
// vertices whose density exceeds `share` of its largest value, every k-th of them in index order
// so that they spread over the region. Empty when nothing exceeds the share or max_arrows <= 0.
std::vector<int> ArrowVertices(const Eigen::VectorXd& density, int max_arrows, double share = 0.05);

}  // namespace mien::runtime
