// Writing files atomically: a reader sees the previous contents or all of the new ones.
#pragma once

#include <sys/types.h>

#include <string>

namespace mien {

// Writes `contents` to a new file beside `path` (".<name>.XXXXXX", given exactly `mode`, fsynced
// and closed) and names it in `temp_path`, leaving `path` untouched; on failure removes it and
// puts "cannot write <path>: it is a directory", "cannot create a file in <folder>: <strerror>"
// or "cannot write <path>: <strerror>" in `error`.
bool WriteTempBeside(const std::string& path, const std::string& contents, mode_t mode, std::string& temp_path,
                     std::string& error);

// WriteTempBeside, then renames the temporary over `path`; on failure `path` keeps its previous
// contents, no temporary is left and `error` is as above (a failed rename: "cannot write <path>: <strerror>").
bool ReplaceAtomically(const std::string& path, const std::string& contents, mode_t mode, std::string& error);

}  // namespace mien
