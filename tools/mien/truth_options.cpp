#include "truth_options.h"

#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <optional>

#include <fmt/format.h>

#include "mien/runtime/mesh_io.h"

namespace mien::cli {

using namespace mien::runtime;

void TruthOptions::Register(CLI::App& app) {
  app.add_option("--neutral", neutral, "Neutral mesh (OBJ, .obj.gz)");
  app.add_option("--target", targets, "AU=PATH[:SIDE] true shape (.obj/.obj.gz, .target, marker .csv); repeatable");
  app.add_option("--ict-dir", ict_dir, "An ICT-FaceKit folder: neutral mesh and expressions/*.obj.gz");
  app.add_option("--ict-shapes", ict_shapes, "With --ict-dir: 'reference', 'all' or NAME,NAME,...")
      ->capture_default_str();
  app.add_option("--range", range, "Score vertices B-E only (default: all; 0-9408 with --ict-dir)");
  app.add_option("--mask", mask, "File of vertex indices to score (whitespace-separated, '#' comments)");
  app.add_option("--threshold", threshold,
                 "Score vertices whose true or modelled movement exceeds this share of the max")
      ->check(FiniteRange(0.0, 1.0))
      ->capture_default_str();
  app.add_option("--mm-per-unit", mm_per_unit, "Millimetres per unit (default: the model's)");
}

int TruthOptions::Parse(const std::string& command, Diagnostics& diagnostics, const CommonOptions& common) {
  specs_.clear();
  std::string error;
  neutral_path_ = neutral;
  if (!ict_dir.empty()) {
    if (neutral_path_.empty()) neutral_path_ = IctNeutralPath(ict_dir);
    if (range.empty() && mask.empty()) range = fmt::format("{}-{}", kIctFaceBegin, kIctFaceEnd);
    if (!IctTargetSpecs(ict_dir, ict_shapes, specs_, error)) return Usage(diagnostics, common, "--ict-shapes", error);
  }
  for (const std::string& text : targets) {
    TargetSpec spec;
    if (!ParseTargetSpec(text, spec, error)) return Usage(diagnostics, common, "--target", error);
    specs_.push_back(spec);
  }
  if (specs_.empty()) return Usage(diagnostics, common, command, "give --target AU=PATH[:SIDE] or --ict-dir DIR");
  return kExitOk;
}

std::vector<std::string> TruthOptions::InputPaths() const {
  std::vector<std::string> paths = {neutral_path_, mask};
  for (const TargetSpec& spec : specs_) paths.push_back(spec.path);
  return paths;
}

int TruthOptions::Score(const AuModel& model, const std::string& model_path, SourceManager& sources,
                        Diagnostics& diagnostics, const CommonOptions& common, std::vector<ScoredUnit>& out,
                        std::string& scored_text, ValidationOptions& options) {
  AuInputs inputs;
  if (!LoadAuInputs(neutral_path_, specs_, sources, diagnostics, inputs)) return Fail(diagnostics, common);

  std::vector<int> scored;
  const int n = static_cast<int>(inputs.neutral.vertices.rows());
  if (!mask.empty()) {
    if (!LoadMask(n, sources, diagnostics, scored)) return Fail(diagnostics, common);
    scored_text = fmt::format("mask {} ({} vertices)", mask, scored.size());
  } else if (n > 0) {
    int b = 0, e = n - 1;
    if (!range.empty()) {
      char dash = 0, extra = 0;
      if (std::sscanf(range.c_str(), "%d%c%d%c", &b, &dash, &e, &extra) != 3 || dash != '-' || b < 0 || e < b)
        return Usage(diagnostics, common, "--range", fmt::format("'{}' is not a vertex range B-E", range));
      if (e >= n) {
        diagnostics.EmitForPath(DiagKind::MeshIndexOutOfRange, "--range",
                                fmt::format("range {} ends past the mesh's {} vertices", range, n));
        return Fail(diagnostics, common);
      }
    }
    for (int i = b; i <= e; ++i) scored.push_back(i);
    scored_text = fmt::format("vertices {}-{}", b, e);
  }
  options.threshold = threshold;
  options.mm_per_unit = mm_per_unit > 0 ? mm_per_unit : model.mm_per_unit;
  out.clear();
  for (const AuTarget& target : inputs.targets) {
    const AuUnit* unit = model.Find(target.spec.au, target.spec.side);
    if (!unit) {
      diagnostics.EmitForPath(
          DiagKind::AuNotInModel, model_path,
          fmt::format("the model has no unit AU{}{}{} for '{}'", target.spec.au,
                      target.spec.side == Side::None ? "" : "_", SideSuffix(target.spec.side), target.spec.path));
      continue;
    }
    ScoredUnit item;
    item.unit = unit;
    if (target.is_markers()) {
      item.points = target.marker_points;
      item.truth = target.marker_displacements;
    } else {
      item.vertices = scored;
      item.points.resize(static_cast<Eigen::Index>(scored.size()), 3);
      item.truth.resize(static_cast<Eigen::Index>(scored.size()), 3);
      for (size_t i = 0; i < scored.size(); ++i) {
        item.points.row(static_cast<Eigen::Index>(i)) = inputs.neutral.vertices.row(scored[i]);
        item.truth.row(static_cast<Eigen::Index>(i)) = target.displacement.row(scored[i]);
      }
    }
    item.row = ValidateUnit(*unit, item.points, item.truth, options);
    item.row.name = fmt::format("AU{}{}{} ({})", unit->au, unit->side == Side::None ? "" : "_", SideSuffix(unit->side),
                                target.spec.name);
    out.push_back(std::move(item));
  }
  if (out.empty()) {
    diagnostics.EmitForPath(DiagKind::AuNotInModel, model_path, "no target matches a unit of the model");
    return Fail(diagnostics, common);
  }
  return kExitOk;
}

bool TruthOptions::LoadMask(int n, SourceManager& sources, Diagnostics& diagnostics, std::vector<int>& out) const {
  std::optional<std::string> text = ReadFileBytes(mask, diagnostics);
  if (!text) return false;
  FileId id = sources.Add(mask, *text);
  const std::string& t = sources.file(id).text();
  std::vector<bool> seen(static_cast<size_t>(n), false);
  size_t i = 0;
  while (i < t.size()) {
    if (t[i] == '#') {
      while (i < t.size() && t[i] != '\n') ++i;
      continue;
    }
    if (std::isspace(static_cast<unsigned char>(t[i])) || t[i] == ',') {
      ++i;
      continue;
    }
    size_t start = i;
    while (i < t.size() && !std::isspace(static_cast<unsigned char>(t[i])) && t[i] != ',' && t[i] != '#') ++i;
    std::string word = t.substr(start, i - start);
    char* end = nullptr;
    long long v = std::strtoll(word.c_str(), &end, 10);
    SourceRange range{id, static_cast<uint32_t>(start), static_cast<uint32_t>(i)};
    if (!end || *end != '\0') {
      diagnostics.Emit(DiagKind::MeshMalformed, range, fmt::format("'{}' is not a vertex index", word));
      return false;
    }
    if (v < 0 || v >= n) {
      diagnostics.Emit(DiagKind::MeshIndexOutOfRange, range,
                       fmt::format("vertex {} is out of range (the mesh has {} vertices)", v, n));
      return false;
    }
    if (!seen[static_cast<size_t>(v)]) out.push_back(static_cast<int>(v));
    seen[static_cast<size_t>(v)] = true;
  }
  if (out.empty()) {
    diagnostics.EmitForPath(DiagKind::MeshMalformed, mask, "the mask lists no vertex");
    return false;
  }
  return true;
}
}  // namespace mien::cli
