# mien_gltf: glTF 2.0 / GLB export of a face mesh with AU morph targets and the timeline's
# weights animation (docs/gltf.md). JSON through nlohmann-json; no other dependency.
add_library(mien_gltf STATIC gltf_export.cpp)
target_include_directories(mien_gltf PUBLIC ${Mien_SOURCE_DIR})
target_link_libraries(mien_gltf PUBLIC mien_runtime PRIVATE nlohmann_json::nlohmann_json fmt::fmt)
target_compile_options(mien_gltf PRIVATE ${MIEN_WARNINGS})
