// The model made visible: the "inspect" member of a preview bundle (docs/preview-bundle.md,
// "inspect"). Per unit of a face's model, the density phi and direction Psi at every vertex
// (mien/runtime/inspect.h), the vertices to draw arrows at, and, given true shapes, the error at
// each scored vertex and `mien validate`'s figures; the page draws them and computes nothing
// but phi * Psi * tau for its intensity slider.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "mien/base/diagnostic.h"
#include "mien/runtime/animate.h"
#include "mien/runtime/validate.h"

namespace mien::preview {

// One true shape scored against one unit of the face's model.
struct InspectTruth {
  const runtime::AuUnit* unit = nullptr;  // Into face->model.units_list.
  std::vector<int> vertices;              // The scored mesh vertices (empty for marker targets).
  Eigen::VectorXd errors;                 // |modelled - true| at tau = 1 per entry of `vertices`.
  runtime::ValidationRow row;             // ValidateUnit's figures for this shape.
};

// Everything the inspect member is made of. `face` must be set and outlive the call.
struct InspectInput {
  const runtime::Face* face = nullptr;
  std::vector<InspectTruth> truths;    // Empty: no true shapes given.
  runtime::ValidationOptions options;  // How `truths` were scored.
  std::string scored_text;             // validate's description of the scored vertices.
};

// The largest model shown: vertices x units at most this (each product costs 16 bytes of phi
// and Psi, about 21 bytes in base64, so the limit is some 42 MB of bundle; a fitted model of the
// ICT face's 26,719 vertices may have 74 units). Checked before anything is computed
// (docs/limits.md).
constexpr double kMaxInspectProducts = 2e6;

// At most this many arrows of Psi per unit: enough to read the field, few enough to stay legible.
constexpr int kMaxInspectArrows = 400;

// Writes the inspect member's JSON object into `json`. Refuses a model past kMaxInspectProducts
// with OutputTooLarge for `output_name`, and a true shape scored on vertices the face does not
// have with TopologyMismatch, before any field is computed. False on error.
bool MakeInspect(const InspectInput& input, const std::string& output_name, std::string& json,
                 Diagnostics& diagnostics);

}  // namespace mien::preview
