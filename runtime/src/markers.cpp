#include "mien/runtime/markers.h"

#include <array>

#include <fmt/format.h>

#include "mien/runtime/mesh_io.h"
#include "text_scan.h"

namespace mien::runtime {

std::optional<MarkerSet> ParseMarkers(const std::string& path, std::string text, SourceManager& sources,
                                      Diagnostics& diagnostics) {
  static const std::array<const char*, 6> kColumns = {"x", "y", "z", "dx", "dy", "dz"};
  internal::ProblemList problems;
  std::array<int, 6> column{-1, -1, -1, -1, -1, -1};
  size_t header_fields = 0;
  bool have_header = false;
  std::vector<double> values;
  std::vector<internal::Token> tokens;
  internal::ForEachLine(text, [&](std::string_view line, uint32_t offset) {
    size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string_view::npos || line[first] == '#') return true;
    internal::SplitLine(line, offset, tokens, /*commas=*/true);
    if (!have_header) {
      have_header = true;
      header_fields = tokens.size();
      for (size_t i = 0; i < tokens.size(); ++i)
        for (size_t c = 0; c < kColumns.size(); ++c)
          if (tokens[i].text == kColumns[c]) {
            if (column[c] >= 0)
              problems.Add(DiagKind::MeshMalformed, tokens[i].offset, tokens[i].end(),
                           fmt::format("column '{}' appears twice", kColumns[c]));
            column[c] = static_cast<int>(i);
          }
      for (size_t c = 0; c < kColumns.size(); ++c)
        if (column[c] < 0)
          problems.Add(DiagKind::MeshMalformed, offset, offset + static_cast<uint32_t>(line.size()),
                       fmt::format("the header has no column '{}' (need x,y,z,dx,dy,dz)", kColumns[c]));
      return problems.empty();
    }
    if (tokens.size() != header_fields) {
      problems.Add(DiagKind::MeshMalformed, offset, offset + static_cast<uint32_t>(line.size()),
                   fmt::format("expected {} fields as in the header, found {}", header_fields, tokens.size()));
      return !problems.full();
    }
    for (size_t c = 0; c < kColumns.size(); ++c) {
      const internal::Token& t = tokens[static_cast<size_t>(column[c])];
      double value = 0;
      if (!internal::ParseDouble(t.text, value))
        problems.Add(DiagKind::MeshMalformed, t.offset, std::max(t.end(), t.offset + 1),
                     fmt::format("'{}' is not a number", t.text));
      else if (!std::isfinite(value))
        problems.Add(DiagKind::MeshNonFinite, t.offset, t.end(), fmt::format("'{}' is not finite", t.text));
      values.push_back(value);
    }
    if (values.size() / 6 > static_cast<size_t>(kMaxMeshVertices)) {
      problems.Add(DiagKind::MeshTooLarge, offset, offset + 1, fmt::format("more than {} markers", kMaxMeshVertices));
      return false;
    }
    return !problems.full();
  });
  if (!problems.empty()) {
    problems.EmitAll(path, std::move(text), sources, diagnostics);
    return std::nullopt;
  }
  if (values.empty()) {
    diagnostics.EmitForPath(DiagKind::EmptyAu, path, fmt::format("'{}' has no marker rows", path));
    return std::nullopt;
  }
  const Eigen::Index n = static_cast<Eigen::Index>(values.size() / 6);
  Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor>> rows(values.data(), n, 6);
  MarkerSet set;
  set.positions = rows.leftCols(3);
  set.displacements = rows.rightCols(3);
  return set;
}

std::optional<MarkerSet> LoadMarkers(const std::string& path, SourceManager& sources, Diagnostics& diagnostics) {
  std::optional<std::string> text = ReadFileBytes(path, diagnostics);
  if (!text) return std::nullopt;
  return ParseMarkers(path, std::move(*text), sources, diagnostics);
}

}  // namespace mien::runtime
