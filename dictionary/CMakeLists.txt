# mien_dictionary: the nonverbal dictionary: entries and the AU catalogue, definitions read from
# Mien modules, the module loader and stdlib search path, the JSON form and the checker.
mien_library(mien_dictionary
  SOURCES src/dictionary.cpp src/definitions.cpp src/loader.cpp src/json_io.cpp src/check.cpp
          src/stdlib_image.cpp ${CMAKE_CURRENT_BINARY_DIR}/generated/stdlib_image_stamp.h
  PUBLIC mien_syntax mien_timeline mien_base)
target_compile_definitions(mien_dictionary PRIVATE MIEN_SOURCE_STDLIB_DIR="${MIEN_SOURCE_STDLIB_DIR}"
  MIEN_BUILD_STDLIB_IMAGE="${PROJECT_BINARY_DIR}/stdlib.image")

# The stdlib image's code stamp (src/stdlib_image.cpp): the version and a hash of the sources
# whose behaviour an image records (how modules are parsed and turned into entries), remade when
# any of them changes, so that an image of other code is never used.
file(GLOB MIEN_IMAGE_STAMPED_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/src/*.h
  ${CMAKE_CURRENT_SOURCE_DIR}/include/mien/dictionary/*.h
  ${PROJECT_SOURCE_DIR}/grammar/*.g4 ${PROJECT_SOURCE_DIR}/grammar/syntax/src/*.cpp
  ${PROJECT_SOURCE_DIR}/grammar/syntax/src/*.h ${PROJECT_SOURCE_DIR}/grammar/syntax/include/mien/syntax/*.h
  ${PROJECT_SOURCE_DIR}/base/src/source.cpp ${PROJECT_SOURCE_DIR}/base/include/mien/base/source.h)
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/stdlib_image_stamp.h
  COMMAND ${CMAKE_COMMAND} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/generated/stdlib_image_stamp.h
          -DVERSION=${PROJECT_VERSION} "-DFILES=${MIEN_IMAGE_STAMPED_SOURCES}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/image_stamp.cmake
  DEPENDS ${MIEN_IMAGE_STAMPED_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/image_stamp.cmake
  COMMENT "Stamping the stdlib image format with the dictionary and syntax sources"
  VERBATIM)
target_include_directories(mien_dictionary PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
if(MIEN_WITH_GRETA)
  add_subdirectory(greta)
endif()
