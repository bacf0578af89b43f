# Fuzz targets (tests/fuzz/targets/*_fuzz.cpp), built two ways:
#
#  * As its own top-level project, with clang, libFuzzer, ASan and UBSan (tools/ci/fuzz.sh):
#      cmake -S tests/fuzz -B build-fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++
#    It pulls in the whole Mien tree (without its benchmarks; with its tests when
#    -DMIEN_FUZZ_WITH_TESTS=ON, as tools/ci/sanitize.sh does) compiled with
#    -fsanitize=fuzzer-no-link,address,undefined and links one libFuzzer binary per target.
#  * From tests/CMakeLists.txt (add_subdirectory(fuzz)) with the normal compiler: the test
#    `fuzz_replay` runs every target over its seeds (tests/fuzz/seeds/<target>/) and every
#    input a fuzzer ever crashed on (tests/fuzz/regressions/<target>/), so findings stay fixed.
#    A new finding's input goes straight to regressions/ with its fix (docs/robustness.md).
set(MIEN_FUZZ_TARGETS parse compile dictionary_json module timing timeline_json lsp stdlib_image)
# The runtime's loaders (built with -DMIEN_BUILD_RUNTIME=ON), and the glTF rig reader of
# `mien export --rig` (runtime/gltf).
set(MIEN_FUZZ_RUNTIME_TARGETS obj makehuman_target markers pc2 model rig)

# Top level when configured on its own; not when the suite it pulls in (MIEN_FUZZ_WITH_TESTS)
# comes back here through tests/CMakeLists.txt, inside the Mien project, for fuzz_replay.
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_LIST_DIR AND NOT PROJECT_NAME STREQUAL "Mien")
  cmake_minimum_required(VERSION 3.20)
  project(MienFuzz LANGUAGES CXX)
  set(CMAKE_CXX_STANDARD 17)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  set(CMAKE_CXX_EXTENSIONS OFF)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "The fuzz build needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  get_filename_component(MIEN_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/../.." ABSOLUTE)
  set(MIEN_FUZZ_SANITIZERS "address,undefined" CACHE STRING "Sanitizers next to libFuzzer")
  # With the test suite too, one clang build serves both CI jobs: the whole suite under ASan and
  # UBSan (tools/ci/sanitize.sh) and the fuzzers (tools/ci/fuzz.sh). The extra coverage
  # instrumentation costs the tests little; a second sanitizer build would cost CI minutes.
  option(MIEN_FUZZ_WITH_TESTS "Also build and register the whole test suite" OFF)
  set(MIEN_BUILD_TESTS ${MIEN_FUZZ_WITH_TESTS} CACHE BOOL "" FORCE)
  set(MIEN_BUILD_BENCH OFF CACHE BOOL "" FORCE)
  if(MIEN_FUZZ_WITH_TESTS)
    enable_testing()  # Here too, so ctest finds the suite from the top of this build tree.
  endif()
  # The runtime's loaders are fuzzed only when its sources are there (fuzz.sh decides).
  option(MIEN_BUILD_RUNTIME "Build runtime/ and fuzz its loaders" OFF)
  # Every object file gets coverage instrumentation and the sanitizers; only the fuzz binaries
  # link libFuzzer's main().
  add_compile_options(-fsanitize=fuzzer-no-link,${MIEN_FUZZ_SANITIZERS} -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -Wno-defaulted-function-deleted)
  add_link_options(-fsanitize=${MIEN_FUZZ_SANITIZERS})
  # clang 14 cannot compile Debian's antlr4-runtime.h (pitfalls.md): our copy comes first.
  include_directories(BEFORE "${CMAKE_CURRENT_SOURCE_DIR}/include")
  # The shared ANTLR runtime: antlr_oom.supp suppresses its leak by library name.
  set(MIEN_ANTLR_STATIC OFF CACHE BOOL "Link the ANTLR4 C++ runtime statically" FORCE)
  add_subdirectory("${MIEN_ROOT}" mien)

  foreach(target IN LISTS MIEN_FUZZ_TARGETS)
    add_executable(${target}_fuzz targets/${target}_fuzz.cpp)
    target_link_libraries(${target}_fuzz PRIVATE mien_compiler mien_dictionary mien_lsp)
    target_compile_definitions(${target}_fuzz PRIVATE MIEN_FUZZ_STDLIB_DIR="${MIEN_ROOT}/stdlib")
    target_link_options(${target}_fuzz PRIVATE -fsanitize=fuzzer)
  endforeach()
  if(MIEN_BUILD_RUNTIME)
    foreach(target IN LISTS MIEN_FUZZ_RUNTIME_TARGETS)
      add_executable(${target}_fuzz targets/${target}_fuzz.cpp)
      target_link_libraries(${target}_fuzz PRIVATE mien_runtime mien_gltf mien_dictionary)  # fuzz_checks.h loads the stdlib
      target_compile_definitions(${target}_fuzz PRIVATE MIEN_FUZZ_STDLIB_DIR="${MIEN_ROOT}/stdlib")
      target_link_options(${target}_fuzz PRIVATE -fsanitize=fuzzer)
    endforeach()
  endif()
  set(MIEN_FUZZ_ALL_TARGETS ${MIEN_FUZZ_TARGETS})
  if(MIEN_BUILD_RUNTIME)
    list(APPEND MIEN_FUZZ_ALL_TARGETS ${MIEN_FUZZ_RUNTIME_TARGETS})
  endif()
  set(MIEN_FUZZ_ALL_TARGETS "${MIEN_FUZZ_ALL_TARGETS}" CACHE INTERNAL "Fuzz targets tools/ci/fuzz.sh runs")
  return()
endif()

# ---- inside the normal build: replay seeds and regressions through every target (paths from
# CMAKE_CURRENT_LIST_DIR)
set(MIEN_FUZZ_REPLAY_SOURCES ${CMAKE_CURRENT_LIST_DIR}/replay_test.cpp)
foreach(target IN LISTS MIEN_FUZZ_TARGETS)
  list(APPEND MIEN_FUZZ_REPLAY_SOURCES ${CMAKE_CURRENT_LIST_DIR}/targets/${target}_fuzz.cpp)
endforeach()
set(MIEN_FUZZ_REPLAY_LIBS mien_compiler mien_dictionary mien_lsp)
if(MIEN_BUILD_RUNTIME)
  foreach(target IN LISTS MIEN_FUZZ_RUNTIME_TARGETS)
    list(APPEND MIEN_FUZZ_REPLAY_SOURCES ${CMAKE_CURRENT_LIST_DIR}/targets/${target}_fuzz.cpp)
  endforeach()
  list(APPEND MIEN_FUZZ_REPLAY_LIBS mien_runtime mien_gltf)
endif()
add_executable(fuzz_replay ${MIEN_FUZZ_REPLAY_SOURCES})
target_include_directories(fuzz_replay PRIVATE ${CMAKE_CURRENT_LIST_DIR}/targets)
target_link_libraries(fuzz_replay PRIVATE ${MIEN_FUZZ_REPLAY_LIBS} GTest::gtest GTest::gtest_main)
target_compile_definitions(fuzz_replay PRIVATE MIEN_FUZZ_REPLAY=1
  MIEN_FUZZ_STDLIB_DIR="${PROJECT_SOURCE_DIR}/stdlib"
  MIEN_FUZZ_CORPUS_DIR="${CMAKE_CURRENT_LIST_DIR}")
target_compile_options(fuzz_replay PRIVATE ${MIEN_WARNINGS})
add_test(NAME fuzz_replay COMMAND fuzz_replay --gtest_filter=FuzzReplay.*)
set_tests_properties(fuzz_replay PROPERTIES TIMEOUT 120 LABELS "fuzz")
