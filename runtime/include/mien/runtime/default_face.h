// The project's own default face: a procedurally generated head with hand-placed AU models.
#pragma once

#include "mien/runtime/au_model.h"
#include "mien/runtime/mesh.h"

namespace mien::runtime {

// A mesh together with the AU models authored for it.
struct DefaultFace {
  Mesh mesh;      // Head surface (quads, a few triangles at the crown) plus two eyeballs.
  AuModel model;  // One unit per AU and side of the standard dictionary, FitStats.method "hand".
};

// The project's procedurally generated face with hand-placed AU models (units: cm, mm_per_unit 10,
// +y up, +z out of the face, +x the subject's left — the same frame as the ICT FaceKit data, so
// models fitted there apply). Deterministic: every call returns the identical mesh and model.
DefaultFace MakeDefaultFace();

}  // namespace mien::runtime
