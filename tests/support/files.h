// Test support: whole-file reads and writes, shell quoting and a scratch folder, shared by the
// tests that drive files and the `mien` binary.
#pragma once

#include <stdlib.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>

#include "support/sanitizer.h"

namespace mien::test {

// The file's bytes; empty if it cannot be read.
inline std::string Slurp(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Writes `text` to `path` as it is, replacing what was there.
inline void Spit(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// `s` in single quotes for /bin/sh, embedded quotes escaped.
inline std::string ShellQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// How a shell command ended: its exit code (128 + N when killed by signal N) and its stderr.
struct Outcome {
  int exit_code = -1;
  std::string err;
};

// Runs `command` through /bin/sh with `dir` as working folder, standard output dropped and
// standard error captured (through `dir`/stderr.txt, removed afterwards).
inline Outcome RunInDir(const std::filesystem::path& dir, const std::string& command) {
  std::filesystem::path err = dir / "stderr.txt";
  std::string line =
      "cd " + ShellQuote(dir.string()) + " && " + command + " 2>" + ShellQuote(err.string()) + " >/dev/null";
  int status = std::system(("/bin/sh -c " + ShellQuote(line)).c_str());
  Outcome o;
  o.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  o.err = Slurp(err);
  std::error_code ec;
  std::filesystem::remove(err, ec);
  return o;
}

// A fresh folder /tmp/<prefix>-XXXXXX, removed with everything in it on destruction.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& prefix) {
    std::string name = "/tmp/" + prefix + "-XXXXXX";
    if (!mkdtemp(name.data())) throw std::runtime_error("mkdtemp failed for " + name);
    path_ = name;
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace mien::test
