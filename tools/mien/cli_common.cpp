#include "tools/mien/cli_common.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>

#include "compiler/diagnostics/render.h"
#include "compiler/diagnostics/sarif.h"
#include "compiler/io/atomic_write.h"

namespace mien::cli {

void CommonOptions::Register(CLI::App& app, bool with_search) {
  app.add_option("--diagnostics-format", diagnostics_format, "How diagnostics are printed")
      ->check(CLI::IsMember({"text", "json", "sarif"}))
      ->capture_default_str();
  app.add_option("--color", color, "Colour diagnostics")->check(CLI::IsMember({"auto", "always", "never"}))->capture_default_str();
  if (with_search) {
    app.add_option("--stdlib", stdlib_dir, "Folder of the standard library (default: $MIEN_STDLIB, the installed one, the source tree's)");
    app.add_option("-I,--include", include_dirs, "Extra folders where @import finds modules");
  }
}

ModuleSearchPath CommonOptions::Search() const {
  ModuleSearchPath search;
  search.stdlib_dir = ResolveStdlibDir(stdlib_dir);
  search.dirs = include_dirs;
  return search;
}

std::string ResolveStdlibDir(const std::string& option) {
  namespace fs = std::filesystem;
  if (!option.empty()) return option;
  if (const char* env = std::getenv("MIEN_STDLIB"); env && *env) return env;
  // The installed location comes before the compiled-in source path: an installed mien must use
  // the stdlib of its own version even while the checkout it was built from still exists.
  std::error_code ec;
  fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    fs::path installed = exe.parent_path() / ".." / "share" / "mien" / "stdlib";
    if (fs::is_directory(installed, ec)) return installed.lexically_normal().string();
  }
  return DefaultStdlibDir();
}

void PrintDiagnostics(const Diagnostics& diagnostics, const CommonOptions& options) {
  if (options.diagnostics_format == "json") {
    std::cerr << RenderJson(diagnostics);
    return;
  }
  if (options.diagnostics_format == "sarif") {
    std::cerr << RenderSarif(diagnostics, kMienVersion);
    return;
  }
  RenderOptions render;
  render.color = options.color == "always" || (options.color == "auto" && isatty(STDERR_FILENO) && std::getenv("NO_COLOR") == nullptr);
  std::cerr << RenderText(diagnostics, render);
}

std::string DepfileText(const std::string& target, const std::vector<std::string>& files) {
  auto escape = [](const std::string& path) {
    std::string out;
    for (char c : path) {
      if (c == ' ' || c == '#') out += '\\';
      if (c == '$') out += '$';
      out += c;
    }
    return out;
  };
  std::string text = escape(target) + ":";
  for (const std::string& f : files) text += " \\\n  " + escape(f);
  return text + "\n";
}

bool WriteFileAtomically(const std::string& path, const std::string& contents, std::string& error) {
  namespace fs = std::filesystem;
  fs::path target(path);
  std::error_code ec;
  fs::file_status status = fs::status(target, ec);
  if (!ec && fs::exists(status) && !fs::is_regular_file(status) && !fs::is_directory(status)) {
    // A device or pipe (/dev/stdout, a FIFO): write straight to it; renaming over it would
    // replace the device node with a regular file.
    FILE* out = std::fopen(path.c_str(), "wb");
    bool ok = out && std::fwrite(contents.data(), 1, contents.size(), out) == contents.size();
    if (out && std::fclose(out) != 0) ok = false;
    if (!ok) error = std::string("cannot write ") + path + ": " + std::strerror(errno);
    return ok;
  }
  return ReplaceAtomically(path, contents, 0644, error);  // Refuses a directory.
}

}  // namespace mien::cli
