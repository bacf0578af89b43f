find_package(GTest REQUIRED)
include(GoogleTest)

# Compiler, dictionary and golden tests: one executable, test files mirroring the sources.
add_library(mien_test_support STATIC support/compile_helpers.cpp)
target_include_directories(mien_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mien_test_support PUBLIC mien_compiler GTest::gtest)
target_compile_definitions(mien_test_support PUBLIC
  MIEN_TEST_STDLIB_DIR="${PROJECT_SOURCE_DIR}/stdlib" MIEN_TEST_SOURCE_ROOT="${PROJECT_SOURCE_DIR}")

add_executable(compiler_tests
  compiler/diagnostics/render_test.cpp
  compiler/diagnostics/sarif_test.cpp
  compiler/io/atomic_write_test.cpp
  compiler/json/sax_dom_test.cpp
  compiler/syntax/parse_test.cpp
  compiler/timeline/timeline_test.cpp
  compiler/sema/instances_test.cpp
  compiler/rules/rules_test.cpp
  dictionary/dictionary_test.cpp)
target_link_libraries(compiler_tests PRIVATE mien_test_support mien_io mien_json_sax GTest::gtest_main)
gtest_discover_tests(compiler_tests DISCOVERY_TIMEOUT 60)

add_executable(golden_tests golden/golden_test.cpp)
target_link_libraries(golden_tests PRIVATE mien_test_support GTest::gtest_main)
gtest_discover_tests(golden_tests WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)

add_subdirectory(compiler/timing)
# Speech: with espeak-ng the library and the WAV beside the timeline, without it the CLI's error.
add_subdirectory(compiler/speech)
if(MIEN_BUILD_RUNTIME)
  add_subdirectory(runtime)
endif()
# Parts that land in steps; each folder brings its own CMakeLists.txt.
foreach(part limits fuzz interop gltf greta)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
# find_package(Mien) and mien_add_scripts from an install and from this build tree.
add_subdirectory(cmake_package)
