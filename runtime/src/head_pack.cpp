// Version 2 of the head asset: a version-1 file, its bytes split into two planes and deflated.
// Kept apart from head.cpp so that tools/pack_head can compile it in without the runtime.
#include <zlib.h>

#include "mien/runtime/head.h"

namespace mien::runtime {
namespace {

void PutU32(std::string& out, uint32_t x) {
  for (int k = 0; k < 4; ++k) out.push_back(static_cast<char>((x >> (8 * k)) & 0xffu));
}

uint32_t GetU32(const std::string& bytes, size_t at) {
  const auto* p = reinterpret_cast<const unsigned char*>(bytes.data()) + at;
  return static_cast<uint32_t>(p[0]) | static_cast<uint32_t>(p[1]) << 8 | static_cast<uint32_t>(p[2]) << 16 |
         static_cast<uint32_t>(p[3]) << 24;
}

}  // namespace

std::string PackHeadBytes(const std::string& v1) {
  // Even bytes first, then odd ones: the high bytes of the float16 deltas, 16-bit indices and
  // float32 mantissas repeat far more than the interleaved stream shows, so deflate finds them.
  std::string planes;
  planes.reserve(v1.size());
  for (size_t start : {size_t{0}, size_t{1}})
    for (size_t i = start; i < v1.size(); i += 2) planes.push_back(v1[i]);
  uLongf packed_size = compressBound(static_cast<uLong>(planes.size()));
  std::string packed(packed_size, '\0');
  // Level 9 and zlib's own framing: the output depends only on the input bytes.
  compress2(reinterpret_cast<Bytef*>(packed.data()), &packed_size, reinterpret_cast<const Bytef*>(planes.data()),
            static_cast<uLong>(planes.size()), 9);
  packed.resize(packed_size);

  std::string out;
  out.append(kHeadMagic, 8);
  PutU32(out, kHeadPackedVersion);
  PutU32(out, static_cast<uint32_t>(v1.size()));
  PutU32(out, static_cast<uint32_t>(packed.size()));
  out += packed;
  PutU32(out, Crc32(out.data(), out.size()));
  return out;
}

std::optional<std::string> UnpackHeadBytes(const std::string& v2, std::string& error) {
  auto fail = [&](const std::string& what) -> std::optional<std::string> {
    error = "head asset: " + what;
    return std::nullopt;
  };
  if (v2.size() < kHeadPackedHeaderBytes + 4) return fail("truncated header");
  if (std::memcmp(v2.data(), kHeadMagic, 8) != 0 || GetU32(v2, 8) != kHeadPackedVersion)
    return fail("not a packed (version 2) mien head asset");
  const uint32_t raw_size = GetU32(v2, 12), packed_size = GetU32(v2, 16);
  if (static_cast<uint64_t>(packed_size) + kHeadPackedHeaderBytes + 4 != v2.size())
    return fail("size " + std::to_string(v2.size()) + " bytes, the header's packed size needs " +
                std::to_string(static_cast<uint64_t>(packed_size) + kHeadPackedHeaderBytes + 4));
  // Deflate cannot shrink data by more than about 1032:1, so a larger claim is a lie: refused
  // before the claimed size is allocated.
  if (raw_size > kHeadMaxUnpackedBytes || raw_size > 1032ull * packed_size + 64)
    return fail("unpacked size " + std::to_string(raw_size) + " bytes is out of range");
  if (Crc32(v2.data(), v2.size() - 4) != GetU32(v2, v2.size() - 4)) return fail("CRC mismatch (file damaged)");

  std::string planes(raw_size, '\0');
  z_stream z{};
  if (inflateInit(&z) != Z_OK) return fail("zlib could not start");
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(v2.data() + kHeadPackedHeaderBytes));
  z.avail_in = packed_size;
  z.next_out = reinterpret_cast<Bytef*>(planes.data());
  z.avail_out = raw_size;
  const int status = inflate(&z, Z_FINISH);
  const bool exact = status == Z_STREAM_END && z.avail_out == 0 && z.avail_in == 0;
  inflateEnd(&z);
  if (!exact) return fail("the packed stream does not inflate to exactly " + std::to_string(raw_size) + " bytes");

  std::string v1(raw_size, '\0');
  const size_t evens = (v1.size() + 1) / 2;
  for (size_t i = 0; i < v1.size(); ++i) v1[i] = planes[i % 2 == 0 ? i / 2 : evens + i / 2];
  return v1;
}

}  // namespace mien::runtime
