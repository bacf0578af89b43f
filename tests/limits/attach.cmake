# Until tests/CMakeLists.txt adds tests/limits and tests/fuzz itself, tools/ci/sanitize.sh (and
# anyone who wants them in a build) passes -DCMAKE_PROJECT_Mien_INCLUDE=<this file>. It runs at
# the end of the top-level project() call and defers including the two CMakeLists.txt until the
# whole top-level CMakeLists.txt has been read, so every library, option and sanitizer flag
# exists by then (deferred code may not add_subdirectory(), hence include()).
cmake_language(DEFER DIRECTORY ${CMAKE_SOURCE_DIR} CALL _mien_attach_robustness_tests)
function(_mien_attach_robustness_tests)
  if(NOT MIEN_BUILD_TESTS)
    return()
  endif()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  include(${PROJECT_SOURCE_DIR}/tests/limits/CMakeLists.txt)
  include(${PROJECT_SOURCE_DIR}/tests/fuzz/CMakeLists.txt)
endfunction()
