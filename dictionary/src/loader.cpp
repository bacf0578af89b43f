#include "mien/dictionary/loader.h"

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>

#include <fmt/format.h>

#include "mien/syntax/parse.h"
#include "mien/dictionary/definitions.h"
#include "mien/dictionary/json_io.h"
#include "mien/dictionary/stdlib_image.h"
#include "loader_internal.h"

#ifndef MIEN_SOURCE_STDLIB_DIR
#define MIEN_SOURCE_STDLIB_DIR ""
#endif

namespace fs = std::filesystem;

namespace mien {
namespace {

// `name` as written in a file of folder `from_dir`.
std::string Joined(const std::string& from_dir, const std::string& name) {
  return (fs::path(name).is_absolute() ? fs::path(name) : fs::path(from_dir) / name).string();
}

}  // namespace

std::string ResolveStdlibDir(const std::string& option) {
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
  return MIEN_SOURCE_STDLIB_DIR;
}

std::string DefaultStdlibDir() { return ResolveStdlibDir(""); }

PathPolicy ScriptPathPolicy(const ModuleSearchPath& search, const std::string& script_path) {
  PathPolicy policy;
  std::string own = fs::path(script_path).parent_path().string();
  policy.AllowFolder(!search.project_dir.empty() ? search.project_dir : own.empty() ? "." : own);
  policy.AllowFolder(search.stdlib_dir);
  for (const std::string& dir : search.dirs) policy.AllowFolder(dir);
  for (const std::string& dir : search.allowed_dirs) policy.AllowFolder(dir);
  return policy;
}

std::string ResolveModule(const std::string& name, bool is_path, const std::string& from_dir,
                          const ModuleSearchPath& search) {
  std::error_code ec;
  if (is_path) {
    fs::path p = Joined(from_dir, name);
    return fs::is_regular_file(p, ec) ? p.lexically_normal().string() : "";
  }
  std::string rel = name;
  std::replace(rel.begin(), rel.end(), '.', '/');
  if (name == "stdlib" || name.rfind("stdlib.", 0) == 0) {
    fs::path p = name == "stdlib" ? fs::path(search.stdlib_dir) / "stdlib.mien"
                                  : fs::path(search.stdlib_dir) / (rel.substr(7) + ".mien");
    return fs::is_regular_file(p, ec) ? p.lexically_normal().string() : "";
  }
  std::vector<std::string> dirs = {from_dir};
  dirs.insert(dirs.end(), search.dirs.begin(), search.dirs.end());
  for (const std::string& dir : dirs) {
    fs::path p = fs::path(dir) / (rel + ".mien");
    if (fs::is_regular_file(p, ec)) return p.lexically_normal().string();
  }
  return "";
}

namespace {

const char* const kModuleDirectives[] = {"module", "import", "expression", "au"};

class Loader {
 public:
  Loader(SourceManager& sources, Diagnostics& diagnostics, const ModuleSearchPath& search, PathPolicy policy,
         LoadResult& result)
      : sources_(sources), diagnostics_(diagnostics), search_(search), policy_(std::move(policy)), result_(result) {}

  std::string Resolve(const std::string& name, bool is_path, const std::string& from_dir) const {
    return ResolveModule(name, is_path, from_dir, search_);
  }

  // Loads one module file (once), imports first. `where` is the import's range for diagnostics.
  void LoadFile(const std::string& path, const std::string& name, SourceRange where) {
    if (std::find(loaded_.begin(), loaded_.end(), path) != loaded_.end()) return;
    if (std::find(stack_.begin(), stack_.end(), path) != stack_.end()) {
      std::string chain;
      for (const std::string& p : stack_) chain += fs::path(p).filename().string() + " -> ";
      diagnostics_.Emit(DiagKind::ImportCycle, where,
                        fmt::format("module {} imports itself: {}{}", name, chain, fs::path(path).filename().string()));
      return;
    }
    std::string text;
    std::string why;
    if (!ReadFile(path, text, &why)) {
      Diagnostic& d =
          diagnostics_.Emit(DiagKind::FileNotReadable, where, fmt::format("cannot read module file {}: {}", path, why));
      if (!where.valid()) d.path = path;
      return;
    }
    result_.files_read.push_back(path);
    const uint64_t hash = image_ || record_ ? ContentHash(text) : 0;
    const ImageModule* cached = ImageFor(path, hash);
    FileId file = sources_.Add(path, std::move(text));
    if (cached) {
      Replay(*cached, path, name, file);
      return;
    }
    // From here on the dictionary holds something the image did not check: what later modules
    // add is checked against it by parsing them.
    pure_ = false;
    if (fs::path(path).extension() == ".json") {
      ImportDictionaryJson(file, diagnostics_, result_.dictionary);
      loaded_.push_back(path);
      return;
    }
    Script module = Parse(file, diagnostics_);
    stack_.push_back(path);
    std::string module_name = name, declared;
    for (const Directive& d : module.directives) {
      if (d.name == "module" && !d.args.empty()) module_name = declared = d.args[0].text;
    }
    LoadImports(module, fs::path(path).parent_path().string());
    stack_.pop_back();
    size_t first_entry = result_.dictionary.entries().size();
    AddDefinitions(module, module_name, result_.dictionary, diagnostics_);
    result_.dictionary.modules().push_back(module_name);
    CheckModuleOnly(module);
    loaded_.push_back(path);
    if (record_) Record(module, path, declared, file, hash, first_entry);
    modules_.push_back(std::move(module));
  }

  // Uses `image` for the stdlib files whose content it matches (stdlib_image.h).
  void UseImage(const StdlibImage* image) {
    image_ = image;
    if (!image_) return;
    for (const ImageModule& m : image_->modules) by_image_path_[StdlibPath(m.path)] = &m;
  }
  // Records every file LoadFile parses into `image` (RecordStdlibLoad).
  void RecordInto(StdlibImage* image) { record_ = image; }
  // Whether a stdlib file read did not match the image (or is missing from it).
  bool image_stale() const { return image_stale_; }

  // Follows each @import of `script` (written in `dir`).
  void LoadImports(const Script& script, const std::string& dir) {
    for (const Directive& d : script.directives) {
      if (d.name != "import") continue;
      if (d.args.empty()) {
        diagnostics_.Emit(DiagKind::BadDirectiveValue, d.name_range,
                          "@import needs a module name, e.g. @import stdlib.emotions");
        continue;
      }
      for (const ValueToken& arg : d.args) {
        if (arg.kind == ValueToken::Kind::Comma) continue;
        bool is_path = arg.kind == ValueToken::Kind::String;
        if (!is_path && arg.kind != ValueToken::Kind::Ident) {
          diagnostics_.Emit(DiagKind::BadDirectiveValue, arg.range, "expected a module name or a quoted path");
          continue;
        }
        if (arg.text == "stdlib.facs" && facs_loaded_) continue;
        // The policy comes first, so that nothing outside it is read, nor even told apart as
        // missing, a directory or a device.
        if (is_path && !policy_.Allows(Joined(dir, arg.text))) {
          EmitNotAllowed(arg);
          continue;
        }
        std::string path = Resolve(arg.text, is_path, dir);
        // A module name found beside the importing file that a symbolic link takes out of the
        // project. Links in the stdlib and -I folders are the user's own set-up (a stdlib made of
        // links into a package store), so the policy is not applied to what is found there.
        if (!path.empty() && !InSearchFolder(path) && !policy_.Allows(path)) {
          EmitNotAllowed(arg);
          continue;
        }
        if (path.empty() && is_path && NotARegularFile(arg.text, dir, arg.range)) continue;
        if (path.empty()) {
          diagnostics_.Emit(DiagKind::UnknownModule, arg.range,
                            is_path
                                ? fmt::format("cannot find dictionary file '{}'", arg.text)
                                : fmt::format("cannot find module '{}' (looked for {}.mien beside the script, in -I "
                                              "folders and in the stdlib at {})",
                                              arg.text, arg.text, search_.stdlib_dir));
          continue;
        }
        LoadFile(path, arg.text, arg.range);
      }
    }
  }

  // A quoted path that names something other than a regular file is reported as what it is
  // (a directory, a device such as /dev/zero, a FIFO that would block), not as missing; true
  // when it emitted that.
  bool NotARegularFile(const std::string& name, const std::string& from_dir, SourceRange where) const {
    std::error_code ec;
    fs::file_status status = fs::status(Joined(from_dir, name), ec);
    if (ec || !fs::exists(status) || fs::is_regular_file(status)) return false;
    diagnostics_.Emit(DiagKind::FileNotReadable, where,
                      fmt::format("cannot read dictionary file '{}': {}", name,
                                  fs::is_directory(status) ? "it is a directory, not a file"
                                                           : "it is not a regular file (a device, FIFO or socket)"));
    return true;
  }

  // True when `path` (as found, links not followed) lies in the stdlib or a -I folder.
  bool InSearchFolder(const std::string& path) const {
    std::error_code ec;
    const fs::path p = fs::absolute(path, ec).lexically_normal();
    auto inside = [&](const std::string& folder) {
      if (folder.empty()) return false;
      const fs::path f = fs::absolute(folder, ec).lexically_normal();
      auto fi = std::mismatch(f.begin(), f.end(), p.begin(), p.end()).first;
      return fi == f.end() || (std::next(fi) == f.end() && fi->empty());  // A trailing '/' on the folder.
    };
    return inside(search_.stdlib_dir) ||
           std::any_of(search_.dirs.begin(), search_.dirs.end(), [&](const std::string& d) { return inside(d); });
  }

  void EmitNotAllowed(const ValueToken& arg) {
    diagnostics_.Emit(DiagKind::PathNotAllowed, arg.range,
                      fmt::format("'{}' is outside the folders a script may read (its project, the stdlib and the -I "
                                  "folders); allow its folder with --allow-path DIR",
                                  arg.text));
  }

  void LoadFacs() {
    std::string path = Resolve("stdlib.facs", false, "");
    if (path.empty()) {
      diagnostics_.EmitForPath(DiagKind::UnknownModule, search_.stdlib_dir,
                               "the FACS catalogue stdlib/facs.mien is missing; set MIEN_STDLIB or --stdlib");
      return;
    }
    LoadFile(path, "stdlib.facs", SourceRange{});
    facs_loaded_ = true;
  }

  // A module holds definitions only.
  void CheckModuleOnly(const Script& module) {
    for (const Directive& d : module.directives) {
      if (std::find(std::begin(kModuleDirectives), std::end(kModuleDirectives), d.name) ==
          std::end(kModuleDirectives)) {
        diagnostics_.Emit(
            DiagKind::UnknownDirective, d.name_range,
            fmt::format("@{} is not allowed in a module; modules hold @module, @import, @expression and @au", d.name));
      }
    }
    if (module.has_dialogue) {
      SourceRange at = module.speech.empty() ? SourceRange{module.file, 0, 0} : module.speech.front().range;
      if (!module.emblems.empty() && (!at.valid() || module.emblems.front().range.begin < at.begin))
        at = module.emblems.front().range;
      diagnostics_.Emit(DiagKind::DialogueInModule, at, "an imported module must not contain dialogue");
    }
  }

 private:
  std::string StdlibPath(const std::string& relative) const {
    return (fs::path(search_.stdlib_dir) / relative).lexically_normal().string();
  }
  bool InStdlib(const std::string& path) const {
    if (search_.stdlib_dir.empty()) return false;
    fs::path rel = fs::path(path).lexically_relative(fs::path(search_.stdlib_dir).lexically_normal());
    return !rel.empty() && *rel.begin() != "..";
  }

  // The image's record of `path` when the dictionary so far holds only what the image checked
  // and `hash` is the ContentHash of the content it was made from; notes a stale image.
  const ImageModule* ImageFor(const std::string& path, uint64_t hash) {
    if (!image_) return nullptr;
    auto it = by_image_path_.find(path);
    if (it == by_image_path_.end()) {
      if (InStdlib(path)) image_stale_ = true;
      return nullptr;
    }
    if (it->second->content_hash != hash) {
      image_stale_ = true;
      return nullptr;
    }
    return image_->clean && pure_ ? it->second : nullptr;
  }

  // Adds what the image recorded for one module, as LoadFile's parse path would: the source is
  // registered, its imports followed through LoadImports, its entries added with their ranges
  // in `file`. A clean image's modules reported nothing, and a dictionary made of them only
  // raises no redefinition or shadowing, so nothing is emitted that the parse path would emit.
  void Replay(const ImageModule& m, const std::string& path, const std::string& name, FileId file) {
    auto in_file = [file](SourceRange& r) {
      if (r.file != kNoFile) r.file = file;
    };
    Script imports;
    if (!m.imports.empty()) {
      Directive d;
      d.name = "import";
      d.args = m.imports;
      for (ValueToken& t : d.args) in_file(t.range);
      imports.directives.push_back(std::move(d));
    }
    stack_.push_back(path);
    LoadImports(imports, fs::path(path).parent_path().string());
    stack_.pop_back();
    const std::string module_name = m.module_name.empty() ? name : m.module_name;
    for (AuInfo a : m.aus) {
      a.module = module_name;
      in_file(a.range);
      result_.dictionary.AddAu(std::move(a));
    }
    for (Expression e : m.entries) {
      e.module = module_name;
      in_file(e.range);
      for (AuSpec& s : e.aus) in_file(s.range);
      for (auto& relation : e.relation_ranges) in_file(relation.second);
      result_.dictionary.Add(std::move(e));
    }
    result_.dictionary.modules().push_back(module_name);
    loaded_.push_back(path);
  }

  // One parsed module into the image being recorded; a range outside its own file or an
  // entry that replaced another makes the image unclean.
  void Record(const Script& module, const std::string& path, const std::string& declared, FileId file, uint64_t hash,
              size_t first_entry) {
    ImageModule m;
    m.path = fs::path(path).lexically_relative(fs::path(search_.stdlib_dir).lexically_normal()).generic_string();
    m.content_hash = hash;
    m.module_name = declared;
    bool ok = InStdlib(path);
    auto own = [&](SourceRange& r) {
      if (r.file != kNoFile && r.file != file) ok = false;
      if (r.file != kNoFile) r.file = 0;
    };
    for (const Directive& d : module.directives) {
      if (d.name != "import") continue;
      for (ValueToken t : d.args) {
        own(t.range);
        m.imports.push_back(std::move(t));
      }
    }
    size_t defined = 0;
    for (const Directive& d : module.directives) defined += d.name == "expression";
    const std::vector<Expression>& entries = result_.dictionary.entries();
    if (entries.size() - first_entry != defined) ok = false;
    for (size_t i = first_entry; i < entries.size(); ++i) {
      Expression e = entries[i];
      if (e.is_override) ok = false;
      own(e.range);
      for (AuSpec& s : e.aus) own(s.range);
      for (auto& relation : e.relation_ranges) own(relation.second);
      m.entries.push_back(std::move(e));
    }
    for (const auto& [au, info] : result_.dictionary.aus()) {
      if (info.range.file != file) continue;
      AuInfo a = info;
      own(a.range);
      m.aus.push_back(std::move(a));
    }
    if (!ok) record_->clean = false;
    record_->modules.push_back(std::move(m));
  }

  SourceManager& sources_;
  Diagnostics& diagnostics_;
  const ModuleSearchPath& search_;
  const PathPolicy policy_;
  LoadResult& result_;
  std::vector<std::string> loaded_, stack_;
  std::vector<Script> modules_;
  bool facs_loaded_ = false;
  const StdlibImage* image_ = nullptr;
  std::map<std::string, const ImageModule*> by_image_path_;  // By the path ResolveModule gives.
  bool pure_ = true;                                         // Everything loaded so far came from the image.
  bool image_stale_ = false;
  StdlibImage* record_ = nullptr;
};

// The image of `search`, read once per load; Refresh rewrites it when it was missing, stale or
// unreadable. A cache: any failure only means parsing the stdlib as without one.
class ImageUse {
 public:
  explicit ImageUse(const ModuleSearchPath& search) : search_(search) {
    if (search_.stdlib_image.empty()) return;
    std::string bytes;
    if (ReadFileLimited(search_.stdlib_image, bytes, kMaxImageBytes) != ReadError::None) return;
    image_ = ParseStdlibImage(bytes);
  }
  const StdlibImage* image() const { return image_ ? &*image_ : nullptr; }
  void Refresh(bool stale) {
    if (search_.stdlib_image.empty() || (image_ && !stale)) return;
    std::string error;
    WriteStdlibImage(search_.stdlib_dir, search_.stdlib_image, error);  // Best effort.
  }

 private:
  // The stdlib image is about 0.2 MB; an image beyond this is not one this code wrote.
  static constexpr size_t kMaxImageBytes = 64u << 20;
  const ModuleSearchPath& search_;
  std::optional<StdlibImage> image_;
};

bool ImportsAnything(const Script& script) {
  return std::any_of(script.directives.begin(), script.directives.end(),
                     [](const Directive& d) { return d.name == "import"; });
}

}  // namespace

LoadResult LoadDictionaryFor(const Script& root, const std::string& root_path, SourceManager& sources,
                             Diagnostics& diagnostics, const ModuleSearchPath& search) {
  LoadResult result;
  ImageUse image(search);
  Loader loader(sources, diagnostics, search, ScriptPathPolicy(search, root_path), result);
  loader.UseImage(image.image());
  loader.LoadFacs();
  std::string dir = fs::path(root_path).parent_path().string();
  if (dir.empty()) dir = ".";
  if (ImportsAnything(root)) {
    loader.LoadImports(root, dir);
  } else {
    std::string path = loader.Resolve("stdlib", false, dir);
    if (path.empty())
      diagnostics.EmitForPath(DiagKind::UnknownModule, search.stdlib_dir,
                              "the standard library stdlib/stdlib.mien is missing");
    else loader.LoadFile(path, "stdlib", SourceRange{});
  }
  AddDefinitions(root, "<script>", result.dictionary, diagnostics);
  image.Refresh(loader.image_stale());
  return result;
}

LoadResult LoadModules(const std::vector<std::string>& names, SourceManager& sources, Diagnostics& diagnostics,
                       const ModuleSearchPath& search) {
  LoadResult result;
  // Modules named on the command line are the user's own choice; what they import is confined
  // as a script's imports are, to their folders, the stdlib and the -I and --allow-path folders.
  PathPolicy policy = ScriptPathPolicy(search, "./module");
  for (const std::string& name : names) policy.AllowFolder(fs::path(name).parent_path().string());
  ImageUse image(search);
  Loader loader(sources, diagnostics, search, std::move(policy), result);
  loader.UseImage(image.image());
  loader.LoadFacs();
  for (const std::string& name : names) {
    bool is_path = name.find('/') != std::string::npos ||
                   (fs::path(name).has_extension() &&
                    (fs::path(name).extension() == ".mien" || fs::path(name).extension() == ".json"));
    std::string path = loader.Resolve(name, is_path, ".");
    if (path.empty()) {
      diagnostics.EmitForPath(DiagKind::UnknownModule, name, fmt::format("cannot find module or file '{}'", name));
      continue;
    }
    loader.LoadFile(path, name, SourceRange{});
  }
  image.Refresh(loader.image_stale());
  return result;
}

void RecordStdlibLoad(const ModuleSearchPath& search, SourceManager& sources, Diagnostics& diagnostics,
                      StdlibImage& image) {
  LoadResult result;
  image.clean = true;
  Loader loader(sources, diagnostics, search, ScriptPathPolicy(search, "./module"), result);
  loader.RecordInto(&image);
  loader.LoadFacs();
  std::string path = loader.Resolve("stdlib", false, ".");
  if (!path.empty()) loader.LoadFile(path, "stdlib", SourceRange{});
  if (path.empty() || !diagnostics.all().empty()) image.clean = false;
  if (!image.clean) {
    for (ImageModule& m : image.modules) m = ImageModule{m.path, m.content_hash, {}, {}, {}, {}};
  }
}

}  // namespace mien
