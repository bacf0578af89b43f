// The inspect member of the preview bundle (docs/preview-bundle.md, "inspect").
#include "mien/preview/inspect.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "mien/base/base64.h"
#include "mien/preview/bundle.h"
#include "mien/runtime/inspect.h"

namespace mien::preview {
namespace {

using json = nlohmann::json;

const char* FormName(runtime::AuForm form) {
  switch (form) {
    case runtime::AuForm::Linear: return "linear";
    case runtime::AuForm::Rotation: return "rotation";
    case runtime::AuForm::Sampled: return "sampled";
  }
  return "linear";
}

template <typename T>
std::string ArrayBase64(const std::vector<T>& values) {
  return Base64(values.data(), values.size() * sizeof(T));
}

}  // namespace

bool MakeInspect(const InspectInput& input, const std::string& output_name, std::string& out,
                 Diagnostics& diagnostics) {
  const runtime::Face& face = *input.face;
  const runtime::Positions& vertices = face.mesh.vertices;
  const Eigen::Index vertex_count = vertices.rows();
  const size_t unit_count = face.model.units_list.size();
  const double products = double(vertex_count) * double(unit_count);
  if (products > kMaxInspectProducts) {
    diagnostics.EmitForPath(DiagKind::OutputTooLarge, output_name,
                            fmt::format("inspecting {} units on {} vertices is {:.0f} vertex x unit products, more "
                                        "than the limit of {:.0f} (docs/limits.md)",
                                        unit_count, vertex_count, products, kMaxInspectProducts));
    return false;
  }
  if (unit_count == 0) {
    diagnostics.EmitForPath(DiagKind::ModelMalformed, face.name, "the model has no unit to inspect");
    return false;
  }
  for (const InspectTruth& truth : input.truths)
    for (int v : truth.vertices)
      if (v < 0 || v >= vertex_count) {
        diagnostics.EmitForPath(
            DiagKind::TopologyMismatch, face.name,
            fmt::format("the true shapes are scored on vertex {}, but the face has {} vertices", v, vertex_count));
        return false;
      }

  // validate's own JSON of the rows, so the page's figures are `mien validate --json`'s numbers.
  std::vector<runtime::ValidationRow> rows;
  for (const InspectTruth& truth : input.truths) rows.push_back(truth.row);
  json validation =
      rows.empty() ? json() : json::parse(runtime::ValidationJson(rows, input.options, input.scored_text));

  json units = json::array();
  for (const runtime::AuUnit& unit : face.model.units_list) {
    Eigen::VectorXd phi = runtime::DensityMap(unit, vertices);
    runtime::Positions psi = runtime::DirectionMap(unit, vertices);
    if (!phi.allFinite() || !psi.allFinite()) {
      diagnostics.EmitForPath(
          DiagKind::ModelMalformed, face.name,
          fmt::format("the {} unit gives a non-finite density or direction", runtime::UnitName(unit)));
      return false;
    }
    std::vector<float> phi_f(static_cast<size_t>(vertex_count)), psi_f(static_cast<size_t>(vertex_count) * 3);
    for (Eigen::Index i = 0; i < vertex_count; ++i) {
      phi_f[size_t(i)] = float(phi(i));
      for (int c = 0; c < 3; ++c) psi_f[size_t(i) * 3 + size_t(c)] = float(psi(i, c));
    }
    std::vector<int> arrows_i = runtime::ArrowVertices(phi, kMaxInspectArrows);
    std::vector<uint32_t> arrows(arrows_i.begin(), arrows_i.end());
    json item = {{"name", runtime::UnitName(unit)}, {"form", FormName(unit.form)}, {"method", unit.fit.method},
                 {"phi", ArrayBase64(phi_f)},       {"psi", ArrayBase64(psi_f)},   {"arrows", ArrayBase64(arrows)}};
    json truths = json::array();
    for (size_t t = 0; t < input.truths.size(); ++t) {
      const InspectTruth& truth = input.truths[t];
      if (truth.unit != &unit) continue;
      std::vector<uint32_t> at(truth.vertices.begin(), truth.vertices.end());
      std::vector<float> errors(size_t(truth.errors.size()));
      for (Eigen::Index i = 0; i < truth.errors.size(); ++i) errors[size_t(i)] = float(truth.errors(i));
      json entry = {{"row", validation["rows"][t]}};
      if (!at.empty()) {
        entry["vertices"] = ArrayBase64(at);
        entry["errors"] = ArrayBase64(errors);
      }
      truths.push_back(std::move(entry));
    }
    if (!truths.empty()) item["truths"] = std::move(truths);
    units.push_back(std::move(item));
  }
  json doc = {{"length_unit", face.model.units}, {"mm_per_unit", face.model.mm_per_unit}, {"units", std::move(units)}};
  if (!rows.empty()) {
    doc["validation"] = {{"threshold", validation["threshold"]},
                         {"vertices", validation["vertices"]},
                         {"summary", validation["summary"]}};
    if (validation.contains("mm_per_unit")) doc["validation"]["mm_per_unit"] = validation["mm_per_unit"];
  }
  out = doc.dump(-1, ' ', false, json::error_handler_t::replace);
  return true;
}

}  // namespace mien::preview
