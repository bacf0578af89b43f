// The paper's Section 5 figures for fitted units against true displacements.
#pragma once

#include <string>
#include <vector>

#include "mien/runtime/au_model.h"
#include "mien/runtime/mesh.h"

namespace mien::runtime {

struct ValidationOptions {
  // A vertex counts when its true or modelled movement exceeds threshold * max true movement.
  double threshold = 0.05;
  double mm_per_unit = 0;  // > 0 adds millimetre columns.
};

// One unit's figures (lengths in model units).
struct ValidationRow {
  std::string name;  // "AU12_L (mouthSmile_L)".
  int au = 0;
  Side side = Side::None;
  std::string form;          // "linear" or "rotation".
  std::string method;        // FitStats::method of the unit.
  int scored = 0;            // Vertices over the threshold.
  double mean_error = 0;     // Mean |modelled - true| over scored vertices.
  double mean_movement = 0;  // Mean |true| over scored vertices.
  double max_movement = 0;   // Max |true| over all given vertices.
  double max_error = 0;      // Max |modelled - true| over scored vertices.
  double mean_ratio = 0;     // mean_error / max_movement.
  double max_ratio = 0;      // max_error / max_movement.
};

// |modelled - true| displacement at tau = 1 of each row of `points` (#P by 3 neutral positions)
// against `truth` (#P by 3): #P values, the per-vertex error that ValidateUnit scores.
Eigen::VectorXd VertexErrors(const AuUnit& unit, const Positions& points, const Positions& truth);

// Scores `unit` at tau = 1 on `points` (#P by 3 neutral positions, already restricted to the
// vertex range or mask) against `truth` (#P by 3 true displacements).
ValidationRow ValidateUnit(const AuUnit& unit, const Positions& points, const Positions& truth,
                           const ValidationOptions& options);

// Median and range of the two ratios, as the paper summarises them.
struct ValidationSummary {
  double median_mean_ratio = 0, min_mean_ratio = 0, max_mean_ratio = 0;
  double median_max_ratio = 0, min_max_ratio = 0, max_max_ratio = 0;
  double mean_error = 0, mean_movement = 0;  // Averages over rows.
};
ValidationSummary Summarize(const std::vector<ValidationRow>& rows);

// The summary sentence: "median mean error / max movement 0.112 (0.061 to 0.170); max error / max
// movement 0.25 to 0.64; mean error 0.091 units (0.91 mm), mean movement ...".
std::string SummaryLine(const ValidationSummary& summary, double mm_per_unit);

// A fixed-width table with one line per row (and mm columns when mm_per_unit > 0).
std::string FormatValidationTable(const std::vector<ValidationRow>& rows, double mm_per_unit);
// CSV with a header line; mm columns when mm_per_unit > 0.
std::string ValidationCsv(const std::vector<ValidationRow>& rows, double mm_per_unit);
// JSON {"format":"mien-validation","version":1,"threshold",..,"rows":[..],"summary":{..}}.
std::string ValidationJson(const std::vector<ValidationRow>& rows, const ValidationOptions& options,
                           const std::string& range_text);

}  // namespace mien::runtime
