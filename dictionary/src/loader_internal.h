// What the loader offers stdlib_image.cpp: the recording load of the whole stdlib.
#pragma once

#include "mien/base/diagnostic.h"
#include "mien/dictionary/loader.h"
#include "mien/dictionary/stdlib_image.h"

namespace mien {

// Loads stdlib.facs and then `stdlib` from `search.stdlib_dir`, as LoadDictionaryFor does for a
// script that imports nothing, and records each module file it read into `image` (clean when the
// load reported nothing and no entry is an override).
void RecordStdlibLoad(const ModuleSearchPath& search, SourceManager& sources, Diagnostics& diagnostics,
                      StdlibImage& image);

}  // namespace mien
