// Finds, parses and loads dictionary modules (Mien modules or dictionary JSON) with their imports.
#pragma once

#include <string>
#include <vector>

#include "mien/base/diagnostic.h"
#include "mien/base/file_io.h"
#include "mien/base/path_policy.h"
#include "mien/syntax/ast.h"
#include "mien/dictionary/dictionary.h"

namespace mien {

// Where module names resolve: `stdlib.x` under `stdlib_dir`, other names under each of `dirs`;
// and which files a script's @import and @timing may name (ScriptPathPolicy).
struct ModuleSearchPath {
  std::string stdlib_dir;
  std::vector<std::string> dirs;
  std::string project_dir;                // The script's project (its mien.project's folder); empty: its own folder.
  std::vector<std::string> allowed_dirs;  // --allow-path: further folders scripts may read from.
  // The pre-checked stdlib image (stdlib_image.h) the loader reads, and rewrites when it is
  // missing, stale or unreadable; empty: every module is parsed and checked (the default).
  std::string stdlib_image;
};

// The folders a script at `script_path` may read through @import and @timing: its project
// folder, the stdlib, the -I folders and the --allow-path folders (docs/robustness.md).
PathPolicy ScriptPathPolicy(const ModuleSearchPath& search, const std::string& script_path);

// The file a module reference written in a file of folder `from_dir` names: a quoted path
// (`is_path`) relative to `from_dir`, `stdlib` / `stdlib.x` in the stdlib, other names as
// a/b.mien beside the file and then in each -I folder. Empty when there is no such regular file.
// It does not apply the path policy: LoadDictionaryFor does.
std::string ResolveModule(const std::string& name, bool is_path, const std::string& from_dir,
                          const ModuleSearchPath& search);

// The standard library folder, by priority: `option` (--stdlib) when not empty, else $MIEN_STDLIB,
// else ../share/mien/stdlib beside the executable (an installed mien uses the stdlib installed
// with it), else the source tree's stdlib/ this binary was built from.
std::string ResolveStdlibDir(const std::string& option);
// ResolveStdlibDir with no option.
std::string DefaultStdlibDir();

// What a dictionary build read, for depfiles and `mien dict` listings.
struct LoadResult {
  Dictionary dictionary;
  std::vector<std::string> files_read;  // Every module file, in load order.
};

// Builds the dictionary a script sees: stdlib.facs, then the modules it imports (`stdlib` when it
// imports none), then its own @expression and @au definitions. `root_path` is the script's path.
LoadResult LoadDictionaryFor(const Script& root, const std::string& root_path, SourceManager& sources,
                             Diagnostics& diagnostics, const ModuleSearchPath& search);

// Loads modules by name ("stdlib", "stdlib.emotions") or by path (".mien" / ".json" files).
LoadResult LoadModules(const std::vector<std::string>& names, SourceManager& sources, Diagnostics& diagnostics,
                       const ModuleSearchPath& search);

}  // namespace mien
