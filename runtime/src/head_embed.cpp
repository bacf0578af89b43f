// The packed default head compiled into the library, so that `mien` needs no data file at run
// time wherever it is installed (base/embed.h: no 2.8 MB array literal for the compiler to parse).
#include "mien/base/embed.h"
#include "mien/runtime/head.h"

#if !defined(MIEN_HEAD_ASSET) || !defined(MIEN_HEAD_AU_TABLE)
#error \
    "MIEN_HEAD_ASSET and MIEN_HEAD_AU_TABLE must be the quoted paths of runtime/head/ict_head.mhead and au_shapes.csv"
#endif

namespace mien::runtime {
namespace {
MIEN_EMBED_FILE(HeadAsset, MIEN_HEAD_ASSET)
MIEN_EMBED_FILE(HeadAuTable, MIEN_HEAD_AU_TABLE)
}  // namespace

std::optional<Head> LoadBuiltinHead(std::string& error) { return ParseHead(std::string(HeadAsset()), error); }

std::string BuiltinAuShapeTable() { return std::string(HeadAuTable()); }

}  // namespace mien::runtime
