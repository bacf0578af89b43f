#include "mien/dictionary/stdlib_image.h"

#include <cstdlib>
#include <cstring>
#include <filesystem>

#include <fmt/format.h>

#include "mien/base/file_io.h"
#include "mien/dictionary/loader.h"
#include "loader_internal.h"
#include "stdlib_image_stamp.h"  // MIEN_STDLIB_IMAGE_STAMP, generated at build time.

#ifndef MIEN_SOURCE_STDLIB_DIR
#define MIEN_SOURCE_STDLIB_DIR ""
#endif
#ifndef MIEN_BUILD_STDLIB_IMAGE
#define MIEN_BUILD_STDLIB_IMAGE ""
#endif

namespace fs = std::filesystem;

namespace mien {
namespace {

constexpr char kMagic[8] = {'M', 'I', 'E', 'N', 'S', 'T', 'D', 'I'};
// Bounds of the reader: far above the stdlib (a few hundred entries, 122 KB of modules), and
// each count is also checked against the bytes left, so no input makes it allocate more than it
// holds.
constexpr uint32_t kMaxModules = 4096;
constexpr uint32_t kMaxString = 1u << 20;
constexpr uint32_t kMaxItems = 1u << 20;

class Writer {
 public:
  void U8(uint8_t v) { out_.push_back(static_cast<char>(v)); }
  void U32(uint32_t v) {
    for (int i = 0; i < 4; ++i) U8(static_cast<uint8_t>(v >> (8 * i)));
  }
  void U64(uint64_t v) {
    for (int i = 0; i < 8; ++i) U8(static_cast<uint8_t>(v >> (8 * i)));
  }
  void I32(int v) { U32(static_cast<uint32_t>(v)); }
  void F64(double v) {
    uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    U64(bits);
  }
  void Str(std::string_view s) {
    U32(static_cast<uint32_t>(s.size()));
    out_.append(s.data(), s.size());
  }
  void Range(const SourceRange& r) {
    U8(r.valid() ? 1 : 0);
    U32(r.begin);
    U32(r.end);
  }
  void Strings(const std::vector<std::string>& v) {
    U32(static_cast<uint32_t>(v.size()));
    for (const std::string& s : v) Str(s);
  }
  void Ints(const std::vector<int>& v) {
    U32(static_cast<uint32_t>(v.size()));
    for (int i : v) I32(i);
  }
  std::string& out() { return out_; }

 private:
  std::string out_;
};

// Reads what Writer wrote; every read checks the bytes left first and sets `ok` false for good
// on the first failure (later reads return defaults), so a caller checks once at the end.
class Reader {
 public:
  explicit Reader(std::string_view in) : in_(in) {}
  bool ok() const { return ok_; }
  bool at_end() const { return pos_ == in_.size(); }
  bool Fail() { return ok_ = false; }

  uint8_t U8() {
    if (!Need(1)) return 0;
    return static_cast<uint8_t>(in_[pos_++]);
  }
  uint32_t U32() {
    if (!Need(4)) return 0;
    uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= static_cast<uint32_t>(static_cast<uint8_t>(in_[pos_++])) << (8 * i);
    return v;
  }
  uint64_t U64() {
    if (!Need(8)) return 0;
    uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= static_cast<uint64_t>(static_cast<uint8_t>(in_[pos_++])) << (8 * i);
    return v;
  }
  int I32() { return static_cast<int>(U32()); }
  double F64() {
    uint64_t bits = U64();
    double v;
    std::memcpy(&v, &bits, sizeof v);
    return v;
  }
  bool Bool() {
    uint8_t v = U8();
    if (v > 1) Fail();
    return v == 1;
  }
  std::string Str() {
    uint32_t n = U32();
    if (n > kMaxString || !Need(n)) return Fail(), std::string();
    std::string s(in_.substr(pos_, n));
    pos_ += n;
    return s;
  }
  SourceRange Range() {
    SourceRange r;
    bool valid = Bool();
    r.begin = U32();
    r.end = U32();
    if (r.end < r.begin) Fail();
    r.file = valid ? 0 : kNoFile;  // 0 marks "this module's file" until the loader maps it.
    return r;
  }
  // A count of items that take at least `min_bytes` each: bounded by the bytes left.
  uint32_t Count(size_t min_bytes, uint32_t max = kMaxItems) {
    uint32_t n = U32();
    if (n > max || (ok_ && n * min_bytes > in_.size() - pos_)) return Fail(), 0;
    return ok_ ? n : 0;
  }
  std::vector<std::string> Strings() {
    std::vector<std::string> v(Count(4));
    for (std::string& s : v) s = Str();
    return v;
  }
  std::vector<int> Ints() {
    std::vector<int> v(Count(4));
    for (int& i : v) i = I32();
    return v;
  }
  std::string_view Bytes(size_t n) {
    if (!Need(n)) return {};
    std::string_view s = in_.substr(pos_, n);
    pos_ += n;
    return s;
  }

 private:
  bool Need(size_t n) {
    if (!ok_ || in_.size() - pos_ < n) return ok_ = false;
    return true;
  }
  std::string_view in_;
  size_t pos_ = 0;
  bool ok_ = true;
};

void WriteAu(Writer& w, const AuInfo& a) {
  w.I32(a.au);
  w.Str(a.name);
  w.Str(a.muscle);
  w.Str(a.region);
  w.U8(a.sides ? 1 : 0);
  w.Ints(a.excludes);
  w.Ints(a.antagonists);
  w.Range(a.range);
}

AuInfo ReadAu(Reader& r) {
  AuInfo a;
  a.au = r.I32();
  a.name = r.Str();
  a.muscle = r.Str();
  a.region = r.Str();
  a.sides = r.Bool();
  a.excludes = r.Ints();
  a.antagonists = r.Ints();
  a.range = r.Range();
  return a;
}

void WriteEntry(Writer& w, const Expression& e) {
  w.Str(e.name);
  w.Strings(e.emblems);
  w.Strings(e.aliases);
  w.U32(static_cast<uint32_t>(e.aus.size()));
  for (const AuSpec& s : e.aus) {
    w.I32(s.au);
    w.U8(static_cast<uint8_t>(s.laterality));
    w.F64(s.intensity);
    w.Range(s.range);
  }
  w.F64(e.onset);
  w.F64(e.apex);
  w.F64(e.offset);
  w.Str(e.category);
  w.Str(e.meaning);
  w.Str(e.usage);
  w.Str(e.source);
  w.Strings(e.opposes);
  w.Strings(e.follows);
  w.U8(static_cast<uint8_t>(e.placement));
  w.U8(e.max_hold ? 1 : 0);
  w.F64(e.max_hold.value_or(0.0));
  w.U32(static_cast<uint32_t>(e.relation_ranges.size()));
  for (const auto& [key, range] : e.relation_ranges) {
    w.Str(key);
    w.Range(range);
  }
  w.Range(e.range);
}

Expression ReadEntry(Reader& r) {
  Expression e;
  e.name = r.Str();
  e.emblems = r.Strings();
  e.aliases = r.Strings();
  e.aus.resize(r.Count(21));
  for (AuSpec& s : e.aus) {
    s.au = r.I32();
    uint8_t side = r.U8();
    if (side > static_cast<uint8_t>(Laterality::Right)) r.Fail();
    s.laterality = static_cast<Laterality>(side);
    s.intensity = r.F64();
    s.range = r.Range();
  }
  e.onset = r.F64();
  e.apex = r.F64();
  e.offset = r.F64();
  e.category = r.Str();
  e.meaning = r.Str();
  e.usage = r.Str();
  e.source = r.Str();
  e.opposes = r.Strings();
  e.follows = r.Strings();
  uint8_t placement = r.U8();
  if (placement > static_cast<uint8_t>(Placement::QuestionEnd)) r.Fail();
  e.placement = static_cast<Placement>(placement);
  bool has_hold = r.Bool();
  double hold = r.F64();
  if (has_hold) e.max_hold = hold;
  uint32_t relations = r.Count(13);
  for (uint32_t i = 0; i < relations && r.ok(); ++i) {
    std::string key = r.Str();
    e.relation_ranges[key] = r.Range();
  }
  e.range = r.Range();
  return e;
}

}  // namespace

std::string_view StdlibImageCodeStamp() { return MIEN_STDLIB_IMAGE_STAMP; }

uint64_t ContentHash(std::string_view bytes) {
  uint64_t h = 1469598103934665603ull;
  for (char c : bytes) {
    h ^= static_cast<uint8_t>(c);
    h *= 1099511628211ull;
  }
  return h;
}

std::string SerializeStdlibImage(const StdlibImage& image) {
  Writer w;
  w.out().append(kMagic, sizeof kMagic);
  w.U32(kStdlibImageFormat);
  w.Str(StdlibImageCodeStamp());
  w.U8(image.clean ? 1 : 0);
  w.U32(static_cast<uint32_t>(image.modules.size()));
  for (const ImageModule& m : image.modules) {
    w.Str(m.path);
    w.U64(m.content_hash);
    w.Str(m.module_name);
    w.U32(static_cast<uint32_t>(m.imports.size()));
    for (const ValueToken& t : m.imports) {
      w.U8(static_cast<uint8_t>(t.kind));
      w.Str(t.text);
      w.Range(t.range);
    }
    w.U32(static_cast<uint32_t>(m.aus.size()));
    for (const AuInfo& a : m.aus) WriteAu(w, a);
    w.U32(static_cast<uint32_t>(m.entries.size()));
    for (const Expression& e : m.entries) WriteEntry(w, e);
  }
  return std::move(w.out());
}

std::optional<StdlibImage> ParseStdlibImage(std::string_view bytes) {
  Reader r(bytes);
  if (r.Bytes(sizeof kMagic) != std::string_view(kMagic, sizeof kMagic)) return std::nullopt;
  if (r.U32() != kStdlibImageFormat || r.Str() != StdlibImageCodeStamp() || !r.ok()) return std::nullopt;
  StdlibImage image;
  image.clean = r.Bool();
  image.modules.resize(r.Count(28, kMaxModules));
  for (ImageModule& m : image.modules) {
    m.path = r.Str();
    m.content_hash = r.U64();
    m.module_name = r.Str();
    m.imports.resize(r.Count(14));
    for (ValueToken& t : m.imports) {
      uint8_t kind = r.U8();
      if (kind > static_cast<uint8_t>(ValueToken::Kind::Plus)) r.Fail();
      t.kind = static_cast<ValueToken::Kind>(kind);
      t.text = r.Str();
      t.range = r.Range();
    }
    m.aus.resize(r.Count(34));
    for (AuInfo& a : m.aus) a = ReadAu(r);
    m.entries.resize(r.Count(87));
    for (Expression& e : m.entries) e = ReadEntry(r);
    if (!r.ok()) return std::nullopt;
  }
  if (!r.ok() || !r.at_end()) return std::nullopt;
  return image;
}

std::optional<StdlibImage> BuildStdlibImage(const std::string& stdlib_dir) {
  if (!fs::is_regular_file(fs::path(stdlib_dir) / "stdlib.mien")) return std::nullopt;
  SourceManager sources;
  Diagnostics diagnostics(sources);
  ModuleSearchPath search;
  search.stdlib_dir = stdlib_dir;
  StdlibImage image;
  RecordStdlibLoad(search, sources, diagnostics, image);
  return image;
}

std::string DefaultStdlibImagePath(const std::string& stdlib_dir) {
  if (const char* env = std::getenv("MIEN_STDLIB_IMAGE"); env && *env)
    return std::string(env) == "off" ? std::string() : std::string(env);
  if (stdlib_dir.empty()) return "";
  std::error_code ec;
  fs::path dir = fs::absolute(stdlib_dir, ec).lexically_normal();
  if (ec) return "";
  if (dir.filename().empty()) dir = dir.parent_path();  // A trailing '/'.
  // The source tree's stdlib, used by the build tree's mien: its image lives in the build tree,
  // generated files staying out of the checkout.
  if (std::string_view(MIEN_BUILD_STDLIB_IMAGE).size() > 0 &&
      dir == fs::path(MIEN_SOURCE_STDLIB_DIR).lexically_normal())
    return MIEN_BUILD_STDLIB_IMAGE;
  fs::path beside = dir.parent_path() / "stdlib.image";
  if (dir.filename() == "stdlib" && fs::is_regular_file(beside, ec)) return beside.string();
  fs::path cache;
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg && fs::path(xdg).is_absolute()) cache = xdg;
  else if (const char* home = std::getenv("HOME"); home && *home) cache = fs::path(home) / ".cache";
  else return "";
  // The code stamp is part of the name, so that two mien versions sharing the cache do not
  // rewrite each other's image on every run.
  std::string key = dir.string() + '\n' + std::string(StdlibImageCodeStamp());
  return (cache / "mien" / fmt::format("stdlib-{:016x}.image", ContentHash(key))).string();
}

bool WriteStdlibImage(const std::string& stdlib_dir, const std::string& path, std::string& error) {
  std::optional<StdlibImage> image = BuildStdlibImage(stdlib_dir);
  if (!image) {
    error = fmt::format("{} has no stdlib.mien", stdlib_dir);
    return false;
  }
  std::error_code ec;
  fs::path parent = fs::path(path).parent_path();
  if (!parent.empty()) fs::create_directories(parent, ec);
  return WriteFileAtomically(path, SerializeStdlibImage(*image), error);
}

}  // namespace mien
