// Parsing a model file's text in the runtime tests, with its diagnostics kept beside the result.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "mien/runtime/model_io.h"
#include "test_util.h"

namespace mien::runtime::testing {

// A parsed model and the diagnostics of its parse (the sources outlive the diagnostics' ranges).
struct ParsedModel {
  SourceManager sources;
  Diagnostics diagnostics{sources};
  std::optional<AuModel> model;
  std::string text() const { return Text(diagnostics); }
};

// ParseModel of `json` as the file "m.json".
inline std::unique_ptr<ParsedModel> ParseModelText(const std::string& json) {
  auto p = std::make_unique<ParsedModel>();
  p->model = ParseModel("m.json", json, p->sources, p->diagnostics);
  return p;
}

}  // namespace mien::runtime::testing
