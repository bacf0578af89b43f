// Invariants every fuzz target checks on the diagnostics a run produced.
#pragma once

#include <string>

#include "compiler/diagnostics/diagnostic.h"
#include "compiler/diagnostics/render.h"
#include "tests/fuzz/targets/fuzz_target.h"

namespace mien::fuzz {

// Every diagnostic range lies inside its file, has a message, and rendering them all works
// (the renderer indexes lines and columns from the ranges, so a bad range shows up there).
inline void CheckDiagnostics(const char* target, const Diagnostics& diagnostics) {
  const SourceManager& sources = diagnostics.sources();
  for (const Diagnostic& d : diagnostics.all()) {
    if (d.message.empty()) Fail(target, "a diagnostic has an empty message");
    if (!d.range.valid()) continue;
    if (d.range.file < 0 || d.range.file >= sources.size()) Fail(target, "a diagnostic names no loaded file");
    size_t size = sources.file(d.range.file).text().size();
    if (d.range.begin > d.range.end || d.range.end > size)
      Fail(target, "diagnostic range [" + std::to_string(d.range.begin) + ", " + std::to_string(d.range.end) +
                       ") outside a file of " + std::to_string(size) + " bytes: " + d.message);
  }
  RenderOptions options;
  options.color = false;
  (void)RenderText(diagnostics, options);
  (void)RenderJson(diagnostics);
}

// The folder of the standard library the fuzzers load (set by tests/fuzz/CMakeLists.txt).
inline std::string StdlibDir() {
  if (const char* env = std::getenv("MIEN_STDLIB")) return env;
  return MIEN_FUZZ_STDLIB_DIR;
}

}  // namespace mien::fuzz
