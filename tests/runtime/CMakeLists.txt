# Runtime unit tests (fast) and the ICT validation table (label "validation").
include(GoogleTest)
find_package(GTest REQUIRED)

add_executable(runtime_tests
  align_test.cpp
  au_targets_test.cpp
  deform_test.cpp
  fit_test.cpp
  forms_test.cpp
  inspect_test.cpp
  head_asset_test.cpp
  head_sampled_test.cpp
  markers_test.cpp
  mesh_io_test.cpp
  model_io_test.cpp
  nelder_mead_test.cpp
  pc2_test.cpp
  validate_test.cpp
)
target_link_libraries(runtime_tests PRIVATE mien_runtime GTest::gtest GTest::gtest_main)
target_include_directories(runtime_tests PRIVATE ${PROJECT_SOURCE_DIR}/runtime/src)  # fit_internal.h
target_compile_definitions(runtime_tests PRIVATE
  MIEN_SHARED_DATA_DEFAULT="${MIEN_SHARED_DATA_DEFAULT}" MIEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(runtime_tests DISCOVERY_TIMEOUT 60)

# Writer/reader agreement of fitted models on both shared data sets and synthetic cases (about
# a minute with the data; the real shapes skip without it).
add_executable(runtime_fit_agreement_tests fit_agreement_test.cpp)
target_link_libraries(runtime_fit_agreement_tests PRIVATE mien_runtime GTest::gtest GTest::gtest_main)
target_compile_definitions(runtime_fit_agreement_tests PRIVATE MIEN_SHARED_DATA_DEFAULT="${MIEN_SHARED_DATA_DEFAULT}")
target_include_directories(runtime_fit_agreement_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)  # support/sanitizer.h
# COST: the slowest tests start first under `ctest -j`, so none of them is left running alone at
# the end of a stage (tools/ci/sanitize.sh; ctest has no timings of its own on a clean tree).
gtest_discover_tests(runtime_fit_agreement_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 COST 100)

# The default head as a viewer sees it: every stdlib entry and common pairs (docs/default-face.md,
# "Tests"); about a minute, so it is its own executable.
add_executable(runtime_head_tests head_parts_test.cpp)
target_link_libraries(runtime_head_tests PRIVATE mien_runtime mien_dictionary GTest::gtest GTest::gtest_main)
target_compile_definitions(runtime_head_tests PRIVATE
  MIEN_SHARED_DATA_DEFAULT="${MIEN_SHARED_DATA_DEFAULT}" MIEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(runtime_head_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900 COST 80)

# head_stills OUT_DIR: positions for the stills in docs/images/head (rendered by head_stills.mjs).
add_executable(head_stills head_stills.cpp)
target_link_libraries(head_stills PRIVATE mien_runtime nlohmann_json::nlohmann_json)

# The twelve-shape ICT table of issue #3; slower (about a minute), so it carries its own label.
add_executable(runtime_validation_tests ict_validation_test.cpp)
target_link_libraries(runtime_validation_tests PRIVATE mien_runtime GTest::gtest GTest::gtest_main)
target_compile_definitions(runtime_validation_tests PRIVATE
  MIEN_SHARED_DATA_DEFAULT="${MIEN_SHARED_DATA_DEFAULT}")
add_test(NAME runtime_ict_validation COMMAND runtime_validation_tests)
set_tests_properties(runtime_ict_validation PROPERTIES LABELS validation TIMEOUT 300 COST 80)

# Speech on the default head (issue 18): a compiled sentence's lips on the ICT mesh, by the path
# of `mien render`; it compiles scripts, so it links the test support (the compiler).
add_executable(runtime_speech_face_tests speech_face_test.cpp)
target_link_libraries(runtime_speech_face_tests PRIVATE mien_runtime mien_test_support GTest::gtest GTest::gtest_main)
gtest_discover_tests(runtime_speech_face_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 COST 50)
