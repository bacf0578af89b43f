find_package(GTest REQUIRED)
include(GoogleTest)
# libxml2 only checks the BML output here (well-formedness, namespaces); mien itself does not link it.
find_package(LibXml2 REQUIRED)

add_executable(interop_tests
  csv_table_test.cpp
  arkit_mapping_test.cpp
  openface_test.cpp
  bml_test.cpp
  bml_sync_test.cpp
  formats_test.cpp
  livelink_test.cpp
  diff_test.cpp smartbody_test.cpp)
target_include_directories(interop_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(interop_tests PRIVATE mien_interop mien_base LibXml2::LibXml2 GTest::gtest GTest::gtest_main)
target_compile_definitions(interop_tests PRIVATE
  MIEN_INTEROP_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data/interop"
  MIEN_INTEROP_STDLIB_DIR="${PROJECT_SOURCE_DIR}/stdlib")
target_compile_options(interop_tests PRIVATE ${MIEN_WARNINGS})
gtest_discover_tests(interop_tests)

# FACSvatar's CSV reader (as tests/data/interop/facsvatar/read_like_facsvatar.py repeats it, with
# Debian's python3-pandas) takes the OpenFace export of samples/exports/scene.mien whole.
add_test(NAME facsvatar_reads_openface_export
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/facsvatar_reads_export.sh $<TARGET_FILE:mien> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/facsvatar)
set_tests_properties(facsvatar_reads_openface_export PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77)
# SmartBody's audio-file voice reading `mien export --format smartbody` (its reader repeated by
# tests/data/interop/smartbody/read_like_smartbody.py, first checked on a real SmartBody file).
add_test(NAME smartbody_reads_speech_export
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/smartbody_reads_export.sh $<TARGET_FILE:mien> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/smartbody)
set_tests_properties(smartbody_reads_speech_export PROPERTIES TIMEOUT 120)
