// Internal: output files appear whole or not at all (temp file in the same directory + rename).
#pragma once

#include <cstdio>
#include <string>

#include "compiler/diagnostics/diagnostic.h"

namespace mien::runtime::internal {

// A temp file beside `path`; Commit() renames it onto `path`, the destructor removes it otherwise.
class AtomicFile {
 public:
  AtomicFile() = default;
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  // Emits OutputNotWritable and returns false if the temp file cannot be created.
  bool Open(const std::string& path, Diagnostics& diagnostics);
  std::FILE* file() { return file_; }
  bool Write(const void* data, size_t size);
  // Flushes, closes and renames; on any earlier write failure emits OutputNotWritable.
  bool Commit(Diagnostics& diagnostics);
  // Drops the temp file.
  void Abandon();

 private:
  std::string path_, temp_path_;
  std::FILE* file_ = nullptr;
  bool failed_ = false;
};

// Writes `bytes` to `path` atomically.
bool WriteFileAtomically(const std::string& path, const std::string& bytes, Diagnostics& diagnostics);

}  // namespace mien::runtime::internal
