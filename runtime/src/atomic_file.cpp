#include "atomic_file.h"

#include <cerrno>
#include <cstring>
#include <random>

#include <fmt/format.h>
#include <unistd.h>

namespace mien::runtime::internal {

AtomicFile::~AtomicFile() { Abandon(); }

bool AtomicFile::Open(const std::string& path, Diagnostics& diagnostics) {
  Abandon();
  path_ = path;
  // A random suffix keeps parallel writers to the same directory apart.
  std::random_device device;
  temp_path_ = fmt::format("{}.tmp-{}-{:08x}", path, static_cast<long>(getpid()), device());
  file_ = std::fopen(temp_path_.c_str(), "wb");
  failed_ = false;
  if (!file_) {
    diagnostics.EmitForPath(DiagKind::OutputNotWritable, path,
                            fmt::format("cannot create '{}': {}", temp_path_, std::strerror(errno)));
    temp_path_.clear();
    return false;
  }
  return true;
}

bool AtomicFile::Write(const void* data, size_t size) {
  if (!file_ || failed_) return false;
  if (size && std::fwrite(data, 1, size, file_) != size) failed_ = true;
  return !failed_;
}

bool AtomicFile::Commit(Diagnostics& diagnostics) {
  if (!file_) return false;
  bool ok = !failed_ && std::fflush(file_) == 0;
  int error = errno;
  if (std::fclose(file_) != 0) ok = false;
  file_ = nullptr;
  if (ok && std::rename(temp_path_.c_str(), path_.c_str()) == 0) {
    temp_path_.clear();
    return true;
  }
  if (ok) error = errno;
  diagnostics.EmitForPath(DiagKind::OutputNotWritable, path_,
                          fmt::format("cannot write '{}': {}", path_, std::strerror(error)));
  Abandon();
  return false;
}

void AtomicFile::Abandon() {
  if (file_) std::fclose(file_);
  file_ = nullptr;
  if (!temp_path_.empty()) std::remove(temp_path_.c_str());
  temp_path_.clear();
}

bool WriteFileAtomically(const std::string& path, const std::string& bytes, Diagnostics& diagnostics) {
  AtomicFile out;
  if (!out.Open(path, diagnostics)) return false;
  out.Write(bytes.data(), bytes.size());
  return out.Commit(diagnostics);
}

}  // namespace mien::runtime::internal
