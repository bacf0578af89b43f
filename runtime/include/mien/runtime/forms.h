// Evaluation of the two AU forms: (1) linear Psi(v) phi(v) tau and (2) weighted rotation.
#pragma once

#include <Eigen/Core>

#include "mien/runtime/au_model.h"
#include "mien/runtime/mesh.h"

namespace mien::runtime {

// Psi(v) of form (3): a unit vector from the angles [a b]^T = A v + c.
Eigen::Vector3d EvaluateDirection(const DirectionField& psi, const Eigen::Vector3d& v);

// phi(v) of form (5): eta exp(-(v - m)^T B (v - m) / 2).
double EvaluateDensity(const Density& phi, const Eigen::Vector3d& v);

// The smoothed-step weight of a rotation at `v`: 0 at projection zero_at, 1 at full_at,
// smoothstep 3u^2 - 2u^3 in between, clamped outside; times min(1, phi_region(v)) if it has a region.
double RotationWeight(const Rotation& rotation, const Eigen::Vector3d& v);

// Displacement of `v` under form (2): rotation by weight(v) * tau * max_angle about the axis
// through the pivot (weighting the angle, not the displacement, keeps lengths rigid).
Eigen::Vector3d RotationDisplacement(const Rotation& rotation, const Eigen::Vector3d& v, double tau);

// Displacement of `v` under `unit` at intensity `tau`, whichever its form.
Eigen::Vector3d UnitDisplacement(const AuUnit& unit, const Eigen::Vector3d& v, double tau);

// Displacements of every row of `points` (#P by 3) under `unit` at `tau`: #P by 3.
Positions UnitDisplacements(const AuUnit& unit, const Positions& points, double tau);

// The unit vector [cos a cos b, sin b, sin a cos b] of form (3).
Eigen::Vector3d DirectionFromAngles(double a, double b);

// Inverse of DirectionFromAngles for a nonzero `direction`: a = atan2(z, x), b = asin(y/|d|).
Eigen::Vector2d AnglesFromDirection(const Eigen::Vector3d& direction);

// Parameter vectors the fitters search over.
// Direction: [A row 0 (3), A row 1 (3), c (2)], 8 values.
Eigen::VectorXd PackDirection(const DirectionField& psi);
DirectionField UnpackDirection(const Eigen::VectorXd& x);  // x has 8 values.
// Density: [eta, m (3), log L00, L10, log L11, L20, L21, log L22], 10 values, with B = L L^T, so
// every vector gives a symmetric positive definite B.
Eigen::VectorXd PackDensity(const Density& phi);  // phi.B must be SPD.
Density UnpackDensity(const Eigen::VectorXd& x);  // x has 10 values.

}  // namespace mien::runtime
