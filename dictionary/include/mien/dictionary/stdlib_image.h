// The pre-checked stdlib image: what loading each standard library module put into the
// dictionary, saved so that a later process adds it again without parsing or checking the
// module (docs/stdlib.md, "The stdlib image"). Each module is trusted only while the file it came
// from hashes to the recorded content hash; anything else in the image is read by a bounded
// reader that rejects, never repairs.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mien/syntax/ast.h"
#include "mien/dictionary/dictionary.h"

namespace mien {

// One stdlib module file as a clean load saw it. Every range in it is an offset pair into this
// file; its `file` is kNoFile until the loader gives the file its id in the run.
struct ImageModule {
  std::string path;                 // Relative to the stdlib folder, '/'-separated ("emotions.mien").
  uint64_t content_hash = 0;        // ContentHash of the file's bytes as read.
  std::string module_name;          // Its @module name; empty when it has none (the importing name is used).
  std::vector<ValueToken> imports;  // The arguments of its @import directives, commas included, in order.
  std::vector<AuInfo> aus;          // The @au entries it defined, in order.
  std::vector<Expression> entries;  // The @expression entries it defined, in order.
};

// The image of one stdlib folder. `clean` is false when loading the whole stdlib reported a
// diagnostic or an entry is an override: then the modules carry only their paths and hashes, so
// that the loader parses them as usual and does not rebuild the image on every run.
struct StdlibImage {
  bool clean = false;
  std::vector<ImageModule> modules;
};

// The image format's version; part of the header with the code stamp below.
constexpr uint32_t kStdlibImageFormat = 1;

// A stamp of the code whose behaviour an image records (the mien version and a hash of the
// dictionary, syntax and grammar sources, made at build time): images of other code are stale.
std::string_view StdlibImageCodeStamp();

// 64-bit FNV-1a of `bytes`: the content hash of a module file.
uint64_t ContentHash(std::string_view bytes);

// The image as bytes (little-endian, length-prefixed; docs/stdlib.md).
std::string SerializeStdlibImage(const StdlibImage& image);

// The image in `bytes`, or nullopt when they are not one whole image of this format and code
// stamp: a wrong header, a length past the end or over its limit, trailing bytes. It reads at
// most `bytes.size()` and allocates in proportion to it, whatever the input.
std::optional<StdlibImage> ParseStdlibImage(std::string_view bytes);

// Loads the whole stdlib of `stdlib_dir` (stdlib.facs, then `stdlib`) and records it. nullopt
// when the folder has no stdlib.mien.
std::optional<StdlibImage> BuildStdlibImage(const std::string& stdlib_dir);

// Where the image of `stdlib_dir` lives: $MIEN_STDLIB_IMAGE when set ("off": no image, empty
// result); for the source tree's stdlib, stdlib.image in the build tree; stdlib.image beside a
// folder named stdlib when an install put one there; else $XDG_CACHE_HOME/mien (or
// ~/.cache/mien)/stdlib-<hash of the folder's path and the code stamp>.image.
std::string DefaultStdlibImagePath(const std::string& stdlib_dir);

// Writes the image of `stdlib_dir` to `path` (atomically); false with `error` set when it cannot.
bool WriteStdlibImage(const std::string& stdlib_dir, const std::string& path, std::string& error);

}  // namespace mien
