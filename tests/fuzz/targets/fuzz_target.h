// One fuzz target = one function over a byte string. The same source builds two ways:
// with clang and libFuzzer (tools/ci/fuzz.sh) it defines LLVMFuzzerTestOneInput; in the normal
// build (MIEN_FUZZ_REPLAY) it registers itself so tests/fuzz/replay_test.cpp can run every
// regression input and seed through it with g++ and the sanitizers of that build.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

namespace mien::fuzz {

using TargetFn = void (*)(std::string_view input);

// Registers `fn` under `name` (replay build only); returns true so it can initialise a static.
bool RegisterTarget(const char* name, TargetFn fn);

// An invariant of the code under test failed: print it and abort so libFuzzer (or the replay
// test, as a crash) reports the input.
[[noreturn]] inline void Fail(const char* target, const std::string& what) {
  std::fprintf(stderr, "mien fuzz target %s: invariant violated: %s\n", target, what.c_str());
  std::abort();
}

}  // namespace mien::fuzz

#ifdef MIEN_FUZZ_REPLAY
#define MIEN_FUZZ_TARGET(name, fn) \
  static const bool mien_fuzz_registered_##name = ::mien::fuzz::RegisterTarget(#name, fn);
#else
#define MIEN_FUZZ_TARGET(name, fn)                                          \
  extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) { \
    fn(std::string_view(reinterpret_cast<const char*>(data), size));        \
    return 0;                                                               \
  }
#endif
