// Long explanations for `mien explain CODE`: why a diagnostic exists and an example that triggers it.
#pragma once

#include <string>

#include "compiler/diagnostics/diagnostic.h"

namespace mien {

// The rationale and an example for `kind`, formatted for a terminal.
std::string ExplainText(DiagKind kind);

}  // namespace mien
