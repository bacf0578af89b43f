// The one translation unit that compiles tinygltf's implementation (the header is Debian's
// libtinygltf-dev, tinygltf 2.7); the macros that leave out stb_image and the file system are set
// for the whole library in CMakeLists.txt, so every file sees the same declarations.
// tinygltf 2.7 still writes files with std::ofstream under TINYGLTF_NO_FS (functions we never call).
#include <fstream>

#define TINYGLTF_IMPLEMENTATION
#include <tiny_gltf.h>
