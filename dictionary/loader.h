// Finds, parses and loads dictionary modules (Mien modules or dictionary JSON) with their imports.
#pragma once

#include <string>
#include <vector>

#include "compiler/diagnostics/diagnostic.h"
#include "compiler/syntax/ast.h"
#include "dictionary/dictionary.h"

namespace mien {

// Where module names resolve: `stdlib.x` under `stdlib_dir`, other names under each of `dirs`.
struct ModuleSearchPath {
  std::string stdlib_dir;
  std::vector<std::string> dirs;
};

// The stdlib folder: $MIEN_STDLIB, else the source tree's stdlib/ this binary was built from,
// else ../share/mien/stdlib next to the executable.
std::string DefaultStdlibDir();

// Why a file could not be read.
enum class ReadError { None, Missing, Directory, Unopenable, TooLarge, Failed };

// Reads a whole file into `out`, at most `limit` bytes: a larger file, or an endless one such as
// /dev/zero, is refused rather than read. Returns ReadError::None on success.
ReadError ReadFileLimited(const std::string& path, std::string& out, size_t limit = 16u << 20);
// "no such file", "it is a directory", "it is larger than the limit of 16 MiB", ...
std::string ReadErrorText(ReadError error, size_t limit = 16u << 20);
// ReadFileLimited with the default limit; on failure sets `error` (if given) to the reason.
bool ReadFile(const std::string& path, std::string& out, std::string* error = nullptr);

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
