# Until tests/CMakeLists.txt adds tests/limits and tests/fuzz itself, tools/ci/sanitize.sh (and
# anyone who wants them in a build) passes -DCMAKE_PROJECT_Mien_INCLUDE=<this file>: it runs at
# the end of the top-level project() call and defers adding the two folders until the whole
# top-level CMakeLists.txt has been read, so every library and variable exists by then.
cmake_language(DEFER DIRECTORY ${CMAKE_SOURCE_DIR} CALL _mien_attach_robustness_tests)
function(_mien_attach_robustness_tests)
  if(NOT MIEN_BUILD_TESTS)
    return()
  endif()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(${PROJECT_SOURCE_DIR}/tests/limits ${CMAKE_BINARY_DIR}/robustness/limits)
  add_subdirectory(${PROJECT_SOURCE_DIR}/tests/fuzz ${CMAKE_BINARY_DIR}/robustness/fuzz)
endfunction()
