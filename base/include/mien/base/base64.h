// Base64 (RFC 4648), for the data URIs of glTF files and the preview page's bundle.
#pragma once

#include <cstddef>
#include <string>

namespace mien {

// Standard base64 of the `size` bytes at `data`, with '=' padding and no line breaks.
std::string Base64(const void* data, size_t size);

}  // namespace mien
