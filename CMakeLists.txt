cmake_minimum_required(VERSION 3.20)
project(Mien VERSION 0.1.0 LANGUAGES CXX)

# The ANTLR 4.7.2 tool's generated code compiles against the 4.9 runtime only as C++17
# (C++20 breaks on its u8 literals), so the whole project stays on C++17.
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(MIEN_BUILD_TESTS "Build the test suite" ON)
option(MIEN_BUILD_BENCH "Build the benchmarks in bench/" ON)
option(MIEN_BUILD_RUNTIME "Build runtime/ and the commands that need it (OFF: compiler only)" ON)
set(MIEN_ARCH "portable" CACHE STRING "Instruction set: portable (default) or native (local benchmarks)")
set(MIEN_SANITIZE "" CACHE STRING "Sanitizers for the whole build, e.g. address,undefined")
option(MIEN_WITH_ESPEAK "Speech timing and WAV output through espeak-ng (its headers at build time, the library opened at run time)" ON)
option(MIEN_WITH_GRETA "Greta face library import (libxml2)" ON)
# Clean builds are dominated by the same header templates (nlohmann::json, fmt, gtest, Eigen)
# instantiated and compiled again in every file; a unity build compiles each target's files in
# batches of 8, so a template is compiled once per batch (CI builds the tree twice from scratch).
option(MIEN_UNITY_BUILD "Compile each target's sources in batches of 8 (faster clean builds)" ON)
if(MIEN_UNITY_BUILD)
  set(CMAKE_UNITY_BUILD ON)
  set(CMAKE_UNITY_BUILD_BATCH_SIZE 8)
endif()

if(MIEN_ARCH STREQUAL "native")
  add_compile_options(-march=native)
elseif(NOT MIEN_ARCH STREQUAL "portable")
  message(FATAL_ERROR "MIEN_ARCH must be 'portable' or 'native', not '${MIEN_ARCH}'")
endif()
if(MIEN_SANITIZE)
  add_compile_options(-fsanitize=${MIEN_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${MIEN_SANITIZE})
endif()

find_package(fmt REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(CLI11 REQUIRED)

# Where the tools find stdlib/ and the default face at run time, unless MIEN_STDLIB says otherwise.
set(MIEN_SOURCE_STDLIB_DIR "${CMAKE_CURRENT_SOURCE_DIR}/stdlib")
set(MIEN_SHARED_DATA_DEFAULT "${CMAKE_CURRENT_SOURCE_DIR}/../shared/data")

set(MIEN_WARNINGS -Wall -Wextra -Wno-unused-parameter)
if(MIEN_UNITY_BUILD AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # In a unity file every .cpp is an included file to gcc, so a class holding a type from its
  # .cpp's anonymous namespace (Deformer::Impl's) warns as if a header did it.
  list(APPEND MIEN_WARNINGS -Wno-subobject-linkage)
endif()

include(cmake/MienLibrary.cmake)
# The libraries in dependency order; each links exactly what it includes (docs/architecture.md,
# checked by tools/ci/check_layers.py).
add_subdirectory(base)
add_subdirectory(timeline)
add_subdirectory(grammar)      # mien_grammar (generated) and grammar/syntax: mien_syntax
add_subdirectory(dictionary)   # and dictionary/greta: mien_greta
add_subdirectory(timing)
add_subdirectory(compiler)
add_subdirectory(interop)
if(MIEN_BUILD_RUNTIME)
  add_subdirectory(runtime)    # and runtime/gltf: mien_gltf
endif()
add_subdirectory(tools)

if(MIEN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MIEN_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# Install and package: bin/mien, share/mien/stdlib, lib/cmake/Mien (find_package(Mien) with
# Mien::mien and mien_add_scripts, docs/build-integration.md). The build tree is a package too:
# -DMien_DIR=<this build dir> works without installing. Fixed relative folders, not GNUInstallDirs:
# mien finds its stdlib at ../share/mien/stdlib beside the executable.
include(CMakePackageConfigHelpers)
install(DIRECTORY stdlib/ DESTINATION share/mien/stdlib)
set(MIEN_PACKAGE_STDLIB_DIR share/mien/stdlib)
configure_package_config_file(cmake/MienConfig.cmake.in ${PROJECT_BINARY_DIR}/cmake/install/MienConfig.cmake
  INSTALL_DESTINATION lib/cmake/Mien PATH_VARS MIEN_PACKAGE_STDLIB_DIR)
# 0.x: a new minor version may change the language, so only the same minor version is compatible.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/MienConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/cmake/install/MienConfig.cmake ${PROJECT_BINARY_DIR}/MienConfigVersion.cmake
  cmake/MienScripts.cmake DESTINATION lib/cmake/Mien)
install(EXPORT MienTargets NAMESPACE Mien:: DESTINATION lib/cmake/Mien)
export(EXPORT MienTargets NAMESPACE Mien:: FILE ${PROJECT_BINARY_DIR}/MienTargets.cmake)
set(MIEN_PACKAGE_STDLIB_DIR ${MIEN_SOURCE_STDLIB_DIR})
configure_package_config_file(cmake/MienConfig.cmake.in ${PROJECT_BINARY_DIR}/MienConfig.cmake
  INSTALL_DESTINATION ${PROJECT_BINARY_DIR} INSTALL_PREFIX ${PROJECT_BINARY_DIR} PATH_VARS MIEN_PACKAGE_STDLIB_DIR)
configure_file(cmake/MienScripts.cmake ${PROJECT_BINARY_DIR}/MienScripts.cmake COPYONLY)
