# mien_compiler: only the phases: settings, resolve, instances, structure, the grammar of
# expressions (src/rules/, one file per rule family), codegen, and the driver that runs them.
mien_library(mien_compiler
  SOURCES src/settings.cpp src/resolve.cpp src/structure.cpp src/instances.cpp
          src/rules/rules.cpp src/rules/exclusive.cpp src/rules/opposing.cpp src/rules/placement.cpp
          src/rules/hold.cpp src/rules/saturation.cpp src/rules/follows.cpp src/rules/speech.cpp
          src/codegen.cpp src/compile.cpp
  PUBLIC mien_dictionary mien_timing mien_syntax mien_timeline mien_base)
