# The CMake package (find_package(Mien), mien_add_scripts): install, build a consumer, check rebuilds.
# Needs Ninja (the consumer is configured with it) and bash.
if(CMAKE_GENERATOR MATCHES "Ninja")
  set(MIEN_PACKAGE_TEST_NINJA "${CMAKE_MAKE_PROGRAM}")
else()
  find_program(MIEN_PACKAGE_TEST_NINJA NAMES ninja ninja-build)
endif()
find_program(MIEN_PACKAGE_TEST_BASH bash)
if(MIEN_PACKAGE_TEST_NINJA AND MIEN_PACKAGE_TEST_BASH)
  add_test(NAME cmake_package
    COMMAND ${MIEN_PACKAGE_TEST_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/run_test.sh ${CMAKE_COMMAND} ${MIEN_PACKAGE_TEST_NINJA}
            ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work $<CONFIG>)
  set_tests_properties(cmake_package PROPERTIES TIMEOUT 180 LABELS package)
else()
  message(STATUS "cmake_package test left out: it needs ninja and bash")
endif()
