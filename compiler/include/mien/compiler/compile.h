// The whole compiler pipeline for one script: parse, load the dictionary, resolve, time, place,
// check the grammar of expressions, generate the timeline.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "mien/base/diagnostic.h"
#include "mien/compiler/settings.h"
#include "mien/timeline/timeline.h"
#include "mien/timing/timing.h"
#include "mien/dictionary/loader.h"

namespace mien {

struct CompileOptions {
  ModuleSearchPath search;   // Where imports resolve (stdlib and -I folders).
  std::string project_file;  // Explicit project file; empty: look for mien.project upwards.
  bool find_project = true;
  std::optional<double> fps;                               // Overrides @fps.
  std::string timing_file;                                 // Overrides @timing.
  std::vector<std::pair<std::string, std::string>> rules;  // Command-line rule severities (name, severity).
  // Library callers get the deterministic text model unless they ask; the `mien` tool asks for Auto.
  SpeechSource speech = SpeechSource::Text;
  std::string voice;         // Overrides @set speech.voice; empty: the script's (default en-us).
  int words_per_minute = 0;  // Overrides @set speech.wpm; 0: the script's (default 175).
  bool visemes = true;       // False (--no-visemes) overrides @set speech.visemes: no speech channels.
  // False: the rules still judge the expressions against the speech's mouth (W0510, W0511), but
  // no speech channels are made. For callers that write no timeline (lint, the language server):
  // the channels are most of a compile's work (about 60 of 80 ms for a 10 KB scene).
  bool speech_channels = true;
};

struct CompileResult {
  Timeline timeline;
  std::vector<std::string> files_read;  // Script, project file, modules and timing file (depfiles).
  bool produced = false;                // A timeline was built (there may still be errors).
  std::vector<int16_t> speech;          // espeak-ng's speech for the timeline (mono PCM); empty otherwise.
  int speech_sample_rate = 0;           // Samples per second of `speech`.
  // Set when the timeline with its speech channels would be past its readers' bounds
  // (TimelineBoundsProblem's text): the speech channels were then not made, and the caller
  // refuses the timeline as if they were there.
  std::string bounds_problem;
};

// Compiles the script at `path`. Every problem is a diagnostic; the caller decides from
// `diagnostics.has_errors()` whether to write output.
CompileResult CompileFile(const std::string& path, const CompileOptions& options, SourceManager& sources,
                          Diagnostics& diagnostics);

// Same for a script already in memory (tests, fuzzing); `path` names it in diagnostics.
CompileResult CompileText(const std::string& path, std::string text, const CompileOptions& options,
                          SourceManager& sources, Diagnostics& diagnostics);

// Sets glibc's allocator up for a process that compiles many or large scripts: freed memory is
// kept for the next script instead of being returned to the system and faulted in again (a
// 1 MB script's parse tree is some 250 MB of small blocks; see docs/performance.md). The `mien`
// tool calls it at start; a host embedding the compiler decides for itself. No-op without glibc.
void KeepFreedMemoryForReuse();

}  // namespace mien
