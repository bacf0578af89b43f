# mien_format's tests (format_test.cpp) and `mien fmt`'s command line (fmt_cli_test.sh).
add_executable(format_tests format_test.cpp)
target_link_libraries(format_tests PRIVATE mien_format mien_test_support nlohmann_json::nlohmann_json GTest::gtest_main)

# The lint benchmark's generator writes the scripts FormatCorpus.LintCorpusScriptsKeepTheirMeaning
# formats (the same generator and seed as bench/lint_corpus, fewer scripts).
find_package(Python3 COMPONENTS Interpreter REQUIRED)
set(MIEN_FORMAT_CORPUS ${CMAKE_CURRENT_BINARY_DIR}/lint_corpus)
add_test(NAME format.corpus.generate
  COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/bench/lint_corpus/generate.py ${PROJECT_SOURCE_DIR}/stdlib
          ${MIEN_FORMAT_CORPUS} --count 150)
set_tests_properties(format.corpus.generate PROPERTIES FIXTURES_SETUP format_corpus)
gtest_discover_tests(format_tests WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "MIEN_FORMAT_CORPUS_DIR=${MIEN_FORMAT_CORPUS}" FIXTURES_REQUIRED format_corpus COST 40)

add_test(NAME format.cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fmt_cli_test.sh $<TARGET_FILE:mien>
  ${PROJECT_SOURCE_DIR})
