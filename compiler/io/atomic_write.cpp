#include "compiler/io/atomic_write.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <vector>

namespace mien {
namespace {

std::string CannotWrite(const std::string& path) { return "cannot write " + path + ": " + std::strerror(errno); }

}  // namespace

bool WriteTempBeside(const std::string& path, const std::string& contents, mode_t mode, std::string& temp_path,
                     std::string& error) {
  namespace fs = std::filesystem;
  fs::path target(path);
  std::error_code ec;
  if (fs::is_directory(target, ec)) {
    error = "cannot write " + path + ": it is a directory";
    return false;
  }
  fs::path dir = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  std::string tmpl = (dir / ("." + target.filename().string() + ".XXXXXX")).string();
  std::vector<char> name(tmpl.begin(), tmpl.end());
  name.push_back('\0');
  int fd = mkstemp(name.data());
  if (fd < 0) {
    error = std::string("cannot create a file in ") + dir.string() + ": " + std::strerror(errno);
    return false;
  }
  bool ok = true;
  size_t written = 0;
  while (ok && written < contents.size()) {
    ssize_t n = ::write(fd, contents.data() + written, contents.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      if (n == 0) errno = EIO;  // No progress and no reason given.
      ok = false;
      break;
    }
    written += static_cast<size_t>(n);
  }
  // mkstemp makes the file 0600.
  if (ok && (::fchmod(fd, mode) != 0 || ::fsync(fd) != 0)) ok = false;
  if (!ok) error = CannotWrite(path);
  if (::close(fd) != 0 && ok) {
    ok = false;
    error = CannotWrite(path);
  }
  if (!ok) {
    ::unlink(name.data());
    return false;
  }
  temp_path = name.data();
  return true;
}

bool ReplaceAtomically(const std::string& path, const std::string& contents, mode_t mode, std::string& error) {
  std::string temp;
  if (!WriteTempBeside(path, contents, mode, temp, error)) return false;
  if (std::rename(temp.c_str(), path.c_str()) != 0) {
    error = CannotWrite(path);
    ::unlink(temp.c_str());
    return false;
  }
  return true;
}

}  // namespace mien
