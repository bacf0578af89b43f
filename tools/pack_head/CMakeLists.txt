# pack_head re-creates runtime/head/ict_head.mhead from the ICT-FaceKit OBJ files
# (runtime/head/README.md). Off by default: the asset is committed and users never need it.
option(MIEN_BUILD_HEAD_PACKER "Build tools/pack_head (re-packs the default head from ICT-FaceKit OBJs)" OFF)
if(MIEN_BUILD_HEAD_PACKER)
  find_package(ZLIB REQUIRED)
  add_executable(pack_head pack_head.cpp ${PROJECT_SOURCE_DIR}/runtime/src/head_pack.cpp)
  # Only head.h's header-only parts (format constants, float16, CRC-32) and the packing of
  # head_pack.cpp are used, not the runtime library.
  target_include_directories(pack_head PRIVATE ${PROJECT_SOURCE_DIR}/runtime/include
                             ${PROJECT_SOURCE_DIR}/timeline/include ${PROJECT_SOURCE_DIR}/base/include)
  target_link_libraries(pack_head PRIVATE Eigen3::Eigen ZLIB::ZLIB)
  target_compile_options(pack_head PRIVATE ${MIEN_WARNINGS})
endif()
