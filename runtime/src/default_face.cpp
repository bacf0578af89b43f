// The default face: the generated mesh and its hand-placed AU models, in one value.
#include "mien/runtime/default_face.h"

#include "default_face_anatomy.h"

namespace mien::runtime {

DefaultFace MakeDefaultFace() {
  DefaultFace face;
  face.mesh = default_face::BuildMesh();
  face.model.units = face.mesh.units;
  face.model.mm_per_unit = face.mesh.mm_per_unit;
  face.model.units_list = default_face::BuildUnits();
  return face;
}

}  // namespace mien::runtime
