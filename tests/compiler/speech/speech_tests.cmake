# Included from compiler/speech/CMakeLists.txt at the end of the top-level directory (see there),
# so paths are spelled from this file's folder.
find_package(GTest REQUIRED)
include(GoogleTest)

if(TARGET mien_speech)
  set(dir ${CMAKE_CURRENT_LIST_DIR})
  add_executable(speech_tests ${dir}/speech_text_test.cpp ${dir}/wav_test.cpp ${dir}/espeak_speech_test.cpp)
  target_link_libraries(speech_tests PRIVATE mien_speech GTest::gtest GTest::gtest_main)
  target_compile_options(speech_tests PRIVATE ${MIEN_WARNINGS})
  gtest_discover_tests(speech_tests DISCOVERY_TIMEOUT 60)
endif()

# Through the `mien` binary: with espeak-ng the WAV beside the timeline, without it the error.
if(TARGET mien AND EXISTS ${CMAKE_CURRENT_LIST_DIR}/speech_cli_test.cpp)
  add_executable(speech_cli_tests ${CMAKE_CURRENT_LIST_DIR}/speech_cli_test.cpp)
  target_link_libraries(speech_cli_tests PRIVATE mien_compiler nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
  target_compile_definitions(speech_cli_tests PRIVATE
    MIEN_SPEECH_MIEN_BIN="$<TARGET_FILE:mien>" MIEN_SPEECH_STDLIB_DIR="${PROJECT_SOURCE_DIR}/stdlib")
  target_compile_options(speech_cli_tests PRIVATE ${MIEN_WARNINGS})
  add_dependencies(speech_cli_tests mien)
  gtest_discover_tests(speech_cli_tests DISCOVERY_TIMEOUT 60)
endif()
