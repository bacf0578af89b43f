#include "mien/runtime/validate.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "mien/runtime/forms.h"

namespace mien::runtime {
namespace {

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

Eigen::VectorXd VertexErrors(const AuUnit& unit, const Positions& points, const Positions& truth) {
  return (UnitDisplacements(unit, points, 1.0) - truth).rowwise().norm();
}

ValidationRow ValidateUnit(const AuUnit& unit, const Positions& points, const Positions& truth,
                           const ValidationOptions& options) {
  ValidationRow row;
  row.au = unit.au;
  row.side = unit.side;
  row.form = AuFormName(unit.form);
  row.method = unit.fit.method;
  Positions modelled = UnitDisplacements(unit, points, 1.0);
  Eigen::VectorXd true_length = truth.rowwise().norm();
  Eigen::VectorXd model_length = modelled.rowwise().norm();
  Eigen::VectorXd error = VertexErrors(unit, points, truth);
  row.max_movement = true_length.size() ? true_length.maxCoeff() : 0;
  const double cut = options.threshold * row.max_movement;
  double error_sum = 0, movement_sum = 0;
  for (Eigen::Index i = 0; i < truth.rows(); ++i) {
    if (!(true_length(i) > cut || model_length(i) > cut)) continue;
    ++row.scored;
    error_sum += error(i);
    movement_sum += true_length(i);
    row.max_error = std::max(row.max_error, error(i));
  }
  if (row.scored > 0) {
    row.mean_error = error_sum / row.scored;
    row.mean_movement = movement_sum / row.scored;
  }
  if (row.max_movement > 0) {
    row.mean_ratio = row.mean_error / row.max_movement;
    row.max_ratio = row.max_error / row.max_movement;
  }
  return row;
}

ValidationSummary Summarize(const std::vector<ValidationRow>& rows) {
  ValidationSummary s;
  if (rows.empty()) return s;
  std::vector<double> mean_ratios, max_ratios;
  for (const ValidationRow& r : rows) {
    mean_ratios.push_back(r.mean_ratio);
    max_ratios.push_back(r.max_ratio);
    s.mean_error += r.mean_error / static_cast<double>(rows.size());
    s.mean_movement += r.mean_movement / static_cast<double>(rows.size());
  }
  s.median_mean_ratio = Median(mean_ratios);
  s.min_mean_ratio = *std::min_element(mean_ratios.begin(), mean_ratios.end());
  s.max_mean_ratio = *std::max_element(mean_ratios.begin(), mean_ratios.end());
  s.median_max_ratio = Median(max_ratios);
  s.min_max_ratio = *std::min_element(max_ratios.begin(), max_ratios.end());
  s.max_max_ratio = *std::max_element(max_ratios.begin(), max_ratios.end());
  return s;
}

std::string SummaryLine(const ValidationSummary& s, double mm_per_unit) {
  std::string line = fmt::format(
      "mean error / max movement: median {:.3f} ({:.3f} to {:.3f}); max error / max movement: median {:.2f} "
      "({:.2f} to {:.2f}); average mean error {:.4f} units",
      s.median_mean_ratio, s.min_mean_ratio, s.max_mean_ratio, s.median_max_ratio, s.min_max_ratio, s.max_max_ratio,
      s.mean_error);
  if (mm_per_unit > 0) line += fmt::format(" ({:.2f} mm)", s.mean_error * mm_per_unit);
  line += fmt::format(", average mean movement {:.4f} units", s.mean_movement);
  if (mm_per_unit > 0) line += fmt::format(" ({:.2f} mm)", s.mean_movement * mm_per_unit);
  return line;
}

std::string FormatValidationTable(const std::vector<ValidationRow>& rows, double mm_per_unit) {
  std::string out = fmt::format("{:<28} {:<8} {:>6} {:>10} {:>10} {:>10} {:>10} {:>8} {:>8}", "unit", "form", "scored",
                                "mean err", "mean mov", "max mov", "max err", "mean/max", "maxe/max");
  if (mm_per_unit > 0) out += fmt::format(" {:>9} {:>9} {:>9}", "err mm", "mov mm", "max mm");
  out += "\n";
  for (const ValidationRow& r : rows) {
    out += fmt::format("{:<28} {:<8} {:>6} {:>10.4f} {:>10.4f} {:>10.4f} {:>10.4f} {:>8.3f} {:>8.3f}", r.name, r.form,
                       r.scored, r.mean_error, r.mean_movement, r.max_movement, r.max_error, r.mean_ratio, r.max_ratio);
    if (mm_per_unit > 0)
      out += fmt::format(" {:>9.2f} {:>9.2f} {:>9.2f}", r.mean_error * mm_per_unit, r.mean_movement * mm_per_unit,
                         r.max_movement * mm_per_unit);
    out += "\n";
  }
  return out;
}

std::string ValidationCsv(const std::vector<ValidationRow>& rows, double mm_per_unit) {
  std::string out =
      "unit,au,side,form,method,scored,mean_error,mean_movement,max_movement,max_error,mean_error_over_max_movement,"
      "max_error_over_max_movement";
  if (mm_per_unit > 0) out += ",mean_error_mm,mean_movement_mm,max_movement_mm,max_error_mm";
  out += "\n";
  for (const ValidationRow& r : rows) {
    out += fmt::format("\"{}\",{},{},{},{},{},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g}", r.name, r.au,
                       SideSuffix(r.side), r.form, r.method, r.scored, r.mean_error, r.mean_movement, r.max_movement,
                       r.max_error, r.mean_ratio, r.max_ratio);
    if (mm_per_unit > 0)
      out += fmt::format(",{:.6g},{:.6g},{:.6g},{:.6g}", r.mean_error * mm_per_unit, r.mean_movement * mm_per_unit,
                         r.max_movement * mm_per_unit, r.max_error * mm_per_unit);
    out += "\n";
  }
  return out;
}

std::string ValidationJson(const std::vector<ValidationRow>& rows, const ValidationOptions& options,
                           const std::string& range_text) {
  nlohmann::json doc;
  doc["format"] = "mien-validation";
  doc["version"] = 1;
  doc["threshold"] = options.threshold;
  doc["vertices"] = range_text;
  if (options.mm_per_unit > 0) doc["mm_per_unit"] = options.mm_per_unit;
  nlohmann::json list = nlohmann::json::array();
  for (const ValidationRow& r : rows) {
    list.push_back({{"unit", r.name},
                    {"au", r.au},
                    {"side", SideSuffix(r.side)},
                    {"form", r.form},
                    {"method", r.method},
                    {"scored", r.scored},
                    {"mean_error", r.mean_error},
                    {"mean_movement", r.mean_movement},
                    {"max_movement", r.max_movement},
                    {"max_error", r.max_error},
                    {"mean_error_over_max_movement", r.mean_ratio},
                    {"max_error_over_max_movement", r.max_ratio}});
  }
  doc["rows"] = list;
  ValidationSummary s = Summarize(rows);
  doc["summary"] = {{"median_mean_ratio", s.median_mean_ratio},   {"min_mean_ratio", s.min_mean_ratio},
                    {"max_mean_ratio", s.max_mean_ratio},         {"median_max_ratio", s.median_max_ratio},
                    {"min_max_ratio", s.min_max_ratio},           {"max_max_ratio", s.max_max_ratio},
                    {"line", SummaryLine(s, options.mm_per_unit)}};
  return doc.dump(2) + "\n";
}

}  // namespace mien::runtime
