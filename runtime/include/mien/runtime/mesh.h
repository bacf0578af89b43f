// A triangle/polygon mesh as the runtime uses it: positions plus faces, with named landmarks.
#pragma once

#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace mien::runtime {

// Row-major so that one vertex is three contiguous floats (the layout PC2 and glTF want).
using Positions = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

// A face mesh. Faces are polygons of vertex indices (0-based, each < vertex count).
struct Mesh {
  Positions vertices;                    // #V by 3 vertex positions.
  std::vector<std::vector<int>> faces;   // #F polygons, each >= 3 indices into `vertices`.
  std::map<std::string, int> landmarks;  // Named vertices ("nose_tip", "chin", ...).
  std::string units = "cm";              // Length unit of `vertices`.
  double mm_per_unit = 10.0;             // Scale to millimetres (validation reports mm).
};

}  // namespace mien::runtime
