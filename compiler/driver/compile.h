// The whole compiler pipeline for one script: parse, load the dictionary, resolve, time, place,
// check the grammar of expressions, generate the timeline.
#pragma once

#include <string>
#include <vector>

#include "compiler/diagnostics/diagnostic.h"
#include "compiler/sema/settings.h"
#include "compiler/timeline/timeline.h"
#include "dictionary/loader.h"

namespace mien {

struct CompileOptions {
  ModuleSearchPath search;            // Where imports resolve (stdlib and -I folders).
  std::string project_file;           // Explicit project file; empty: look for mien.project upwards.
  bool find_project = true;
  std::optional<double> fps;          // Overrides @fps.
  std::string timing_file;            // Overrides @timing.
  std::vector<std::pair<std::string, std::string>> rules;  // Command-line rule severities (name, severity).
};

struct CompileResult {
  Timeline timeline;
  std::vector<std::string> files_read;  // Script, project file, modules and timing file (depfiles).
  bool produced = false;                // A timeline was built (there may still be errors).
};

// Compiles the script at `path`. Every problem is a diagnostic; the caller decides from
// `diagnostics.has_errors()` whether to write output.
CompileResult CompileFile(const std::string& path, const CompileOptions& options, SourceManager& sources,
                          Diagnostics& diagnostics);

// Same for a script already in memory (tests, fuzzing); `path` names it in diagnostics.
CompileResult CompileText(const std::string& path, std::string text, const CompileOptions& options,
                          SourceManager& sources, Diagnostics& diagnostics);

}  // namespace mien
