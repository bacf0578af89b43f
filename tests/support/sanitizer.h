// Test support: what the suite does differently under the sanitizers (tools/ci/sanitize.sh).
// Header-only, so the runtime's tests take it without linking the test support library.
#pragma once

#include <cstddef>
#include <vector>

namespace mien::test {

// True in a build with AddressSanitizer (tools/ci/sanitize.sh). It reserves terabytes of address
// space at start, so a child under `ulimit -v` cannot even start, and it makes CPU-bound work
// several times slower, so CPU-time bounds of the plain build do not apply to it.
#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kUnderAddressSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
inline constexpr bool kUnderAddressSanitizer = true;
#else
inline constexpr bool kUnderAddressSanitizer = false;
#endif
#else
inline constexpr bool kUnderAddressSanitizer = false;
#endif

// The items a corpus-wide test checks: all of them in the plain build; under AddressSanitizer
// every `stride`-th one, the last always included. The sanitizer stage looks for memory errors
// and undefined behaviour in code that runs the same way for every item of a corpus, while each
// item costs 10-50 times its plain time there; the plain build still checks every item
// (docs/contributing.md, "Build settings that keep CI inside its time").
template <class T>
std::vector<T> SanitizerSample(const std::vector<T>& items, size_t stride = 8) {
  if (!kUnderAddressSanitizer || stride <= 1) return items;
  std::vector<T> sample;
  for (size_t i = 0; i < items.size(); i += stride) sample.push_back(items[i]);
  if (!items.empty() && (items.size() - 1) % stride != 0) sample.push_back(items.back());
  return sample;
}

}  // namespace mien::test
