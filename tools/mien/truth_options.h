// The true shapes a fitted model is scored against: the option group of `mien validate`, which
// `mien preview --inspect` takes too (one definition, so the two cannot drift apart).
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "mien/base/diagnostic.h"
#include "mien/runtime/au_model.h"
#include "mien/runtime/au_targets.h"
#include "mien/runtime/validate.h"
#include "cli_common.h"

namespace mien::cli {

// One true shape paired with the model's unit for it, scored as `mien validate` scores it.
struct ScoredUnit {
  const runtime::AuUnit* unit = nullptr;  // Into the model given to TruthOptions::Score.
  std::vector<int> vertices;              // Mesh vertex of each row of points/truth; empty for markers.
  runtime::Positions points, truth;       // #P by 3 neutral positions and true displacements.
  runtime::ValidationRow row;             // ValidateUnit's figures, named "AU12_L (target name)".
};

// --neutral, --target, --ict-dir, --ict-shapes, --range, --mask, --threshold and --mm-per-unit.
struct TruthOptions {
  std::string neutral, ict_dir, ict_shapes = "reference", range, mask;
  std::vector<std::string> targets;
  double threshold = 0.05, mm_per_unit = 0;

  void Register(CLI::App& app);
  // Whether any true shape was given.
  bool given() const { return !targets.empty() || !ict_dir.empty(); }
  // Parses --target and --ict-dir into the list of shapes (nothing is read yet): kExitOk, or the
  // usage error's exit code after printing it (none given is a usage error of `command`).
  int Parse(const std::string& command, Diagnostics& diagnostics, const CommonOptions& common);
  // The files Parse named (the neutral mesh, the mask, each shape), for CheckOutputs.
  std::vector<std::string> InputPaths() const;

  // Reads the parsed shapes and scores each against its unit of `model` (read from `model_path`)
  // at tau = 1 over the vertex range or mask. Returns kExitOk with `out`, `scored_text` and
  // `options` filled, or the exit code after the diagnostics (an unreadable shape, a bad range or
  // mask, no shape matching a unit). A shape whose unit the model lacks is AuNotInModel.
  int Score(const runtime::AuModel& model, const std::string& model_path, SourceManager& sources,
            Diagnostics& diagnostics, const CommonOptions& common, std::vector<ScoredUnit>& out,
            std::string& scored_text, runtime::ValidationOptions& options);

 private:
  bool LoadMask(int n, SourceManager& sources, Diagnostics& diagnostics, std::vector<int>& out) const;
  std::vector<runtime::TargetSpec> specs_;
  std::string neutral_path_;
};

}  // namespace mien::cli
