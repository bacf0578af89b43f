// The glTF tests' helpers: a base64 decoder and little-endian reads, written apart from the
// exporter's so that the tests check its output independently (their inputs are encoded with
// mien::Base64, which tests/base checks against RFC 4648), and the timeline both tests animate.
#pragma once

#include <cstdint>
#include <string>

#include "mien/timeline/timeline.h"

namespace mien::gltf_test {

// The bytes of standard base64 `text`, up to its first character outside the alphabet.
inline std::string DecodeBase64(const std::string& text) {
  std::string out;
  uint32_t acc = 0;
  int bits = 0;
  for (char c : text) {
    int v = c >= 'A' && c <= 'Z'   ? c - 'A'
            : c >= 'a' && c <= 'z' ? c - 'a' + 26
            : c >= '0' && c <= '9' ? c - '0' + 52
            : c == '+'             ? 62
            : c == '/'             ? 63
                                   : -1;
    if (v < 0) break;
    acc = acc << 6 | uint32_t(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out += char((acc >> bits) & 0xFF);
    }
  }
  return out;
}

// The little-endian u32 at byte `at` of `bytes` (which holds at least at + 4 bytes).
inline uint32_t ReadU32(const std::string& bytes, size_t at) {
  uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = v << 8 | uint8_t(bytes[at + size_t(i)]);
  return v;
}

// One track ("Ann") at 10 fps over one second, from `source`: AU12 on both sides rising 0 -> 1 and
// the jaw (AU26, a rotation unit) opening to 0.5 and closing again; not yet sampled.
inline Timeline SmileAndJawTimeline(const std::string& source) {
  Timeline timeline;
  timeline.source = source;
  timeline.fps = 10;
  timeline.duration = 1.0;
  Track track;
  track.speaker = "Ann";
  for (Side side : {Side::Left, Side::Right}) {
    Channel channel;
    channel.au = 12;
    channel.side = side;
    channel.curves.push_back({0, {{0.0, 0.0}, {1.0, 1.0}}});
    track.channels.push_back(channel);
  }
  Channel jaw;
  jaw.au = 26;
  jaw.curves.push_back({1, {{0.0, 0.0}, {0.5, 0.5}, {1.0, 0.0}}});
  track.channels.push_back(jaw);
  timeline.tracks.push_back(track);
  return timeline;
}

}  // namespace mien::gltf_test
