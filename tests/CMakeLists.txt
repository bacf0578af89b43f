# The suite's own files need no -O2: the libraries they test are built as shipped, and test code
# (gtest macros, JSON fixtures) costs twice the compile time at -O2 -g for no faster run.
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  set(MIEN_TEST_CXX_FLAGS_DEFAULT "-O1 -gline-tables-only")
else()
  set(MIEN_TEST_CXX_FLAGS_DEFAULT "-O1 -g1")
endif()
set(MIEN_TEST_CXX_FLAGS "${MIEN_TEST_CXX_FLAGS_DEFAULT}" CACHE STRING
    "Compile flags appended for the test suite's own sources (after the build type's)")
separate_arguments(MIEN_TEST_CXX_FLAGS_LIST UNIX_COMMAND "${MIEN_TEST_CXX_FLAGS}")
add_compile_options(${MIEN_TEST_CXX_FLAGS_LIST})

find_package(GTest REQUIRED)
include(GoogleTest)

# Helpers every test may use; tests include them as "support/...", "limits/..." from tests/.
add_library(mien_test_support STATIC support/compile_helpers.cpp)
target_include_directories(mien_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mien_test_support PUBLIC mien_compiler GTest::gtest)
target_compile_definitions(mien_test_support PUBLIC
  MIEN_TEST_STDLIB_DIR="${PROJECT_SOURCE_DIR}/stdlib" MIEN_TEST_SOURCE_ROOT="${PROJECT_SOURCE_DIR}")

# Unit tests of the libraries up to the compiler: one executable, folders mirroring the libraries.
add_executable(compiler_tests
  base/render_test.cpp
  base/sarif_test.cpp
  base/file_io_test.cpp
  base/json_sax_test.cpp
  base/base64_test.cpp
  syntax/parse_test.cpp
  timeline/timeline_test.cpp
  compiler/instances_test.cpp
  compiler/rules_test.cpp
  compiler/scenes_test.cpp
  compiler/speech_test.cpp
  dictionary/dictionary_test.cpp
  dictionary/stdlib_image_test.cpp)
target_link_libraries(compiler_tests PRIVATE mien_test_support GTest::gtest_main)
gtest_discover_tests(compiler_tests DISCOVERY_TIMEOUT 60)

# The one golden runner: script cases, command cases through the binary, kind coverage.
add_executable(golden_tests golden/golden_test.cpp)
target_link_libraries(golden_tests PRIVATE mien_test_support GTest::gtest_main)
target_compile_definitions(golden_tests PRIVATE MIEN_GOLDEN_MIEN_BIN="$<TARGET_FILE:mien>")
add_dependencies(golden_tests mien)
gtest_discover_tests(golden_tests WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)

add_subdirectory(timing)
add_subdirectory(timing/speech)
if(MIEN_WITH_GRETA)
  add_subdirectory(dictionary/greta)
endif()
add_subdirectory(interop)
add_subdirectory(limits)
add_subdirectory(fuzz)
if(MIEN_BUILD_RUNTIME)
  add_subdirectory(runtime)
  add_subdirectory(gltf)
endif()
# find_package(Mien) and mien_add_scripts from an install and from this build tree.
add_subdirectory(cmake_package)
add_subdirectory(format)    # mien_format and `mien fmt`
add_subdirectory(lsp)       # `mien lsp`: a test client over pipes, headless Neovim
add_subdirectory(layering)
add_subdirectory(editors)   # the VS Code extension: build, grammar and unit tests (npm)
add_subdirectory(preview)   # the preview page in headless Chromium (npm, chromium)
add_subdirectory(docs)
