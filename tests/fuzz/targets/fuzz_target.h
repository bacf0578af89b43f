// One fuzz target = one function over a byte string. The same source builds two ways:
// with clang and libFuzzer (tools/ci/fuzz.sh) it defines LLVMFuzzerTestOneInput; in the normal
// build (MIEN_FUZZ_REPLAY) it registers itself so tests/fuzz/replay_test.cpp can run every
// regression input and seed through it with g++ and the sanitizers of that build.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <ctime>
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

// ---- per-input budgets (issue 17: OSS-Fuzz's 25 s and 2.5 GB per input would hide a
// quadratic pass; every input up to 1 MB must take under 2 s and 512 MB in a plain build)
//
// CPU time: 0.4 s plus 20 s per MB of input, times kSanitizerSlowdown under libFuzzer's
// instrumented build (ASan + UBSan + coverage run 5-10x slower than -O2): 2.41 s for a 4 KB
// script under the sanitizers, 0.48 s in the replay build. The fixed part covers what a target
// does for any input: the lsp target starts a server that loads and checks the whole stdlib (a
// 287-byte input took 1.33 s under the sanitizers, against the old 0.25 s x 5). Memory (libFuzzer
// build, through the sanitizer allocator's hooks): at most 64 MB plus 256 bytes per input byte live at once (ANTLR
// keeps about 150 bytes per input byte). tools/ci/fuzz.sh sets -timeout and -rss_limit_mb above
// these, as a backstop for what the budget cannot see (a hang inside one call).
namespace mien::fuzz {

#if defined(__SANITIZE_ADDRESS__)
#define MIEN_FUZZ_UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define MIEN_FUZZ_UNDER_ASAN 1
#endif
#endif
#if defined(MIEN_FUZZ_UNDER_ASAN)
constexpr double kSanitizerSlowdown = 5;  // libFuzzer's build, and the suite under tools/ci/sanitize.sh.
#elif !defined(NDEBUG)
constexpr double kSanitizerSlowdown = 4;  // A Debug build (-O0).
#else
constexpr double kSanitizerSlowdown = 1;
#endif

inline double CpuBudgetSeconds(size_t size) {
  return (0.4 + 20.0 * static_cast<double>(size) / 1e6) * kSanitizerSlowdown;
}
inline size_t MemoryBudgetBytes(size_t size) { return (size_t{64} << 20) + 256 * size; }

#if !defined(MIEN_FUZZ_REPLAY) && defined(__has_include)
#if __has_include(<sanitizer/allocator_interface.h>)
#define MIEN_FUZZ_TRACK_MEMORY 1
#endif
#endif

#ifdef MIEN_FUZZ_TRACK_MEMORY
// Live bytes and their peak since the input started, from the sanitizer allocator's hooks.
inline long long& LiveBytes() {
  static long long live = 0;
  return live;
}
inline long long& PeakBytes() {
  static long long peak = 0;
  return peak;
}
#endif

// Runs `fn` on `input` and aborts (a finding) when it used more CPU time or memory than the
// budget for an input of that size.
inline void RunWithinBudget(const char* target, TargetFn fn, std::string_view input) {
#ifdef MIEN_FUZZ_TRACK_MEMORY
  PeakBytes() = LiveBytes();
  const long long base = LiveBytes();
#endif
  std::clock_t start = std::clock();
  fn(input);
  double seconds = static_cast<double>(std::clock() - start) / CLOCKS_PER_SEC;
  if (seconds > CpuBudgetSeconds(input.size()))
    Fail(target, "an input of " + std::to_string(input.size()) + " bytes took " + std::to_string(seconds) +
                     " s of CPU time; the budget is " + std::to_string(CpuBudgetSeconds(input.size())) + " s");
#ifdef MIEN_FUZZ_TRACK_MEMORY
  long long used = PeakBytes() - base;
  if (used > static_cast<long long>(MemoryBudgetBytes(input.size())))
    Fail(target, "an input of " + std::to_string(input.size()) + " bytes had " + std::to_string(used >> 20) +
                     " MB allocated at once; the budget is " + std::to_string(MemoryBudgetBytes(input.size()) >> 20) +
                     " MB");
#endif
}

}  // namespace mien::fuzz

#ifdef MIEN_FUZZ_TRACK_MEMORY
#include <sanitizer/allocator_interface.h>
// One definition per fuzz binary (each target is its own executable in the libFuzzer build).
#define MIEN_FUZZ_MEMORY_HOOKS                                                                                       \
  extern "C" void mien_fuzz_malloc_hook(const volatile void*, size_t size) {                                         \
    long long live = ::mien::fuzz::LiveBytes() += static_cast<long long>(size);                                      \
    if (live > ::mien::fuzz::PeakBytes()) ::mien::fuzz::PeakBytes() = live;                                          \
  }                                                                                                                  \
  extern "C" void mien_fuzz_free_hook(const volatile void* p) {                                                      \
    ::mien::fuzz::LiveBytes() -= static_cast<long long>(__sanitizer_get_allocated_size(const_cast<const void*>(p))); \
  }                                                                                                                  \
  extern "C" int LLVMFuzzerInitialize(int*, char***) {                                                               \
    __sanitizer_install_malloc_and_free_hooks(mien_fuzz_malloc_hook, mien_fuzz_free_hook);                           \
    return 0;                                                                                                        \
  }
#else
#define MIEN_FUZZ_MEMORY_HOOKS
#endif

#ifdef MIEN_FUZZ_REPLAY
#define MIEN_FUZZ_TARGET(name, fn)                                                                                   \
  static void mien_fuzz_budgeted_##name(std::string_view input) { ::mien::fuzz::RunWithinBudget(#name, fn, input); } \
  static const bool mien_fuzz_registered_##name = ::mien::fuzz::RegisterTarget(#name, mien_fuzz_budgeted_##name);
#else
#define MIEN_FUZZ_TARGET(name, fn)                                                                         \
  MIEN_FUZZ_MEMORY_HOOKS                                                                                   \
  extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {                                \
    ::mien::fuzz::RunWithinBudget(#name, fn, std::string_view(reinterpret_cast<const char*>(data), size)); \
    return 0;                                                                                              \
  }
#endif
