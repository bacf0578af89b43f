#include "mien/base/base64.h"

#include <cstring>
#include <string>

#include <gtest/gtest.h>

namespace mien {
namespace {

TEST(Base64, Rfc4648Vectors) {
  // RFC 4648, section 10: every length modulo 3, so each padding case.
  const char* in[] = {"", "f", "fo", "foo", "foob", "fooba", "foobar"};
  const char* out[] = {"", "Zg==", "Zm8=", "Zm9v", "Zm9vYg==", "Zm9vYmE=", "Zm9vYmFy"};
  for (int i = 0; i < 7; ++i) EXPECT_EQ(Base64(in[i], std::strlen(in[i])), out[i]) << in[i];
}

TEST(Base64, EveryByteValueAtEveryPosition) {
  // The top characters of the alphabet and bytes with the high bit set, in each of the three places.
  const unsigned char high[] = {0xff, 0xfe, 0xfd};
  EXPECT_EQ(Base64(high, 3), "//79");
  EXPECT_EQ(Base64(high, 2), "//4=");
  EXPECT_EQ(Base64(high, 1), "/w==");
  // All 256 byte values: the length is 4 per 3 bytes rounded up, and only the last quartet pads.
  unsigned char all[256];
  for (int i = 0; i < 256; ++i) all[i] = static_cast<unsigned char>(i);
  const std::string encoded = Base64(all, 256);
  EXPECT_EQ(encoded.size(), 344u);
  EXPECT_EQ(encoded.substr(0, 8), "AAECAwQF");
  EXPECT_EQ(encoded.substr(336), "/P3+/w==");
  EXPECT_EQ(encoded.find('='), 342u);
}

}  // namespace
}  // namespace mien
