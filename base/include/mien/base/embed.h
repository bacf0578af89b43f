// Files compiled into a library, so that an installed `mien` needs no data file for them.
#pragma once

#include <cstddef>
#include <string_view>

// MIEN_EMBED_FILE(name, "path") defines `std::string_view name()`, the bytes of the file at the
// string literal `path` (an absolute path the build passes in a definition), copied into
// .rodata by GNU as `.incbin` at assembly time (ELF): no array literal for the compiler to parse,
// whatever the file's size. Use it at namespace scope in one .cpp file per name; the labels are
// local to that object file.
#define MIEN_EMBED_FILE(name, path)                                                                                    \
  asm(".pushsection .rodata.mien_embed_" #name                                                                         \
      ", \"a\", @progbits\n"                                                                                           \
      ".balign 16\n"                                                                                                   \
      "mien_embed_" #name                                                                                              \
      "_begin:\n"                                                                                                      \
      ".incbin \"" path                                                                                                \
      "\"\n"                                                                                                           \
      "mien_embed_" #name                                                                                              \
      "_end:\n"                                                                                                        \
      ".popsection\n");                                                                                                \
  extern "C" const char mien_embed_##name##_begin[];                                                                   \
  extern "C" const char mien_embed_##name##_end[];                                                                     \
  std::string_view name() {                                                                                            \
    return {mien_embed_##name##_begin, static_cast<std::size_t>(mien_embed_##name##_end - mien_embed_##name##_begin)}; \
  }
