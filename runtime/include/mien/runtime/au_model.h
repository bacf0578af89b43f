// The paper's parametric model of one Action Unit on one side (Wojdel & Rothkrantz 2000, sec. 3-4).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "mien/timeline/timeline.h"  // mien::Side

namespace mien::runtime {

// Form (3): Psi(v) = [cos a cos b, sin b, sin a cos b] with [a b]^T = A v + c.
struct DirectionField {
  Eigen::Matrix<double, 2, 3> A = Eigen::Matrix<double, 2, 3>::Zero();
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
};

// Form (5): phi(v) = eta exp(-(v - m)^T B (v - m) / 2), B = L L^T symmetric positive definite by
// construction from the lower-triangular factor L (its diagonal kept positive via exp in fitting).
struct Density {
  double eta = 0;
  Eigen::Vector3d m = Eigen::Vector3d::Zero();
  Eigen::Matrix3d B = Eigen::Matrix3d::Identity();
};

// Form (2) for large movements: a rotation by weight(v) * tau * max_angle about `axis` through
// `pivot`, weight(v) a smoothed step along `falloff_direction` (1 at `full_at`, 0 at `zero_at`).
struct Rotation {
  Eigen::Vector3d pivot = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();                // Unit rotation axis.
  double max_angle_rad = 0;                                       // Angle at tau = 1 (signed).
  Eigen::Vector3d falloff_direction = -Eigen::Vector3d::UnitY();  // Unit; weight rises along it.
  double full_at = 0;  // Projection onto falloff_direction where the weight reaches 1.
  double zero_at = 0;  // Projection where the weight is 0.
  // Optional region of influence (the jaw): the step is multiplied by min(1, phi(v)) with phi of
  // form (5), so the rotating part can end along a closed curve (mouth corners, cheeks).
  bool has_region = false;
  Density region;
};

// Form "sampled": a unit measured on one mesh that carries its own displacement of each moving
// vertex at tau = 1 (exact on that mesh: the natural form when the person's shapes are
// available), and optionally a screw motion of some vertices (a jaw, an eyeball) so that large
// rotations stay rotations at every intensity instead of straight-line blends.
struct SampledField {
  int vertex_count = 0;      // Vertices of the mesh it was measured on; other meshes cannot use it.
  std::vector<int> indices;  // #K strictly increasing indices of the vertices that move.
  Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor> deltas;  // #K by 3, displacement at tau = 1.
  // The screw, applied after every unit's displacements are added: vertex turn_indices[j] turns
  // by turn_weights[j] * tau * angle_rad about the unit `axis` through `pivot` and slides
  // turn_weights[j] * tau * slide along it. No screw when turn_indices is empty.
  std::vector<int> turn_indices;    // #J strictly increasing vertex indices.
  std::vector<float> turn_weights;  // #J weights in [0, 1].
  Eigen::Vector3d pivot = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();
  double angle_rad = 0;  // Signed, right-hand rule about `axis`, at tau = 1 and weight 1.
  double slide = 0;      // Model units along `axis` at tau = 1 and weight 1.

  bool has_screw() const { return !turn_indices.empty(); }
};

enum class AuForm { Linear, Rotation, Sampled };

// The form's name in model files and reports: "linear", "rotation" or "sampled".
inline const char* AuFormName(AuForm form) {
  return form == AuForm::Rotation ? "rotation" : form == AuForm::Sampled ? "sampled" : "linear";
}

// Fit statistics stored with a fitted unit (all lengths in model units).
struct FitStats {
  std::string method;  // "two-step-nelder-mead", "levenberg-marquardt", "hand", "sampled".
  std::string points;  // How the measured points were chosen ("top300+random300", ...).
  int point_count = 0;
  double mean_error = 0;  // Mean |modelled - measured| displacement over the points.
  int evaluations = 0;
  double seconds = 0;
};

// One AU on one side: its form and parameters.
struct AuUnit {
  int au = 0;
  Side side = Side::None;
  AuForm form = AuForm::Linear;
  DirectionField psi;    // Used when form == Linear.
  Density phi;           // Used when form == Linear.
  Rotation rotation;     // Used when form == Rotation.
  SampledField sampled;  // Used when form == Sampled.
  FitStats fit;
};

// A person's (or the default face's) set of fitted units.
struct AuModel {
  static constexpr int kFormatVersion = 2;  // 2 added the sampled form; 1 still reads.
  std::string units = "cm";
  double mm_per_unit = 10.0;
  std::vector<AuUnit> units_list;

  // The unit for (au, side); nullptr if absent.
  const AuUnit* Find(int au, Side side) const;
};

}  // namespace mien::runtime
