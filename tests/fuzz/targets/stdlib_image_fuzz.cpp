// Fuzzes the stdlib image reader (mien/dictionary/stdlib_image.h). The input is the image after
// its header (magic, format and code stamp), which the target writes itself, so that the seeds
// stay valid when the code stamp changes. What the reader accepts must write back to bytes that
// read again to the same image.
#include <string>

#include "mien/dictionary/stdlib_image.h"
#include "fuzz_checks.h"

namespace {

void FuzzStdlibImage(std::string_view input) {
  using namespace mien;
  // An empty image ends with its clean flag (1 byte) and module count (4 bytes).
  std::string header = SerializeStdlibImage(StdlibImage{});
  header.resize(header.size() - 5);
  std::optional<StdlibImage> image = ParseStdlibImage(header + std::string(input));
  if (!image) return;
  std::string written = SerializeStdlibImage(*image);
  std::optional<StdlibImage> again = ParseStdlibImage(written);
  if (!again) fuzz::Fail("stdlib_image", "an image the reader accepted does not read again once written");
  if (SerializeStdlibImage(*again) != written) fuzz::Fail("stdlib_image", "write -> read -> write is not stable");
}

}  // namespace

MIEN_FUZZ_TARGET(stdlib_image, FuzzStdlibImage)
