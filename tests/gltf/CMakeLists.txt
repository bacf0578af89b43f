# glTF export tests: structure read back (gltf_tests) and the Khronos validator on a compiled
# sample (gltf_validate_*; skipped when node or the npm package gltf-validator is absent).
include(GoogleTest)
find_package(GTest REQUIRED)

add_executable(gltf_tests gltf_export_test.cpp gltf_rig_test.cpp)
target_link_libraries(gltf_tests PRIVATE mien_gltf nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
target_compile_definitions(gltf_tests PRIVATE MIEN_GLTF_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data/gltf")
gtest_discover_tests(gltf_tests DISCOVERY_TIMEOUT 60)

add_executable(gltf_write_samples write_samples.cpp)
target_link_libraries(gltf_write_samples PRIVATE mien_gltf mien_compiler)

# Where `npm install --prefix DIR gltf-validator` put the validator; env MIEN_GLTF_VALIDATOR_DIR
# overrides it when the tests run.
set(MIEN_GLTF_VALIDATOR_DIR "${CMAKE_BINARY_DIR}/node" CACHE PATH
    "npm prefix holding node_modules/gltf-validator for the glTF validation tests")
find_program(MIEN_NODE_EXECUTABLE node)

set(_out "${CMAKE_CURRENT_BINARY_DIR}")
add_test(NAME gltf_write_samples
  COMMAND gltf_write_samples ${Mien_SOURCE_DIR}/samples/hello.mien ${Mien_SOURCE_DIR}/stdlib ${_out})
set_tests_properties(gltf_write_samples PROPERTIES FIXTURES_SETUP gltf_samples)
foreach(_ext gltf glb)
  if(MIEN_NODE_EXECUTABLE)
    add_test(NAME gltf_validate_${_ext}
      COMMAND ${MIEN_NODE_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/validate.js ${MIEN_GLTF_VALIDATOR_DIR} ${_out}/hello.${_ext} ${_out}/rotations.${_ext})
  else()
    add_test(NAME gltf_validate_${_ext}
      COMMAND sh -c "echo 'SKIP: node is not installed (the Khronos glTF validator runs on node)'; exit 77")
  endif()
  set_tests_properties(gltf_validate_${_ext} PROPERTIES
    FIXTURES_REQUIRED gltf_samples SKIP_RETURN_CODE 77 TIMEOUT 120)
endforeach()

# The export sample's glTF and GLB through the validator (its text exports are golden command
# cases: tests/golden/commands/exports.test).
add_test(NAME gltf_validate_exports
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/validate_exports.sh $<TARGET_FILE:mien> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/exports "${MIEN_NODE_EXECUTABLE}" "${MIEN_GLTF_VALIDATOR_DIR}")
set_tests_properties(gltf_validate_exports PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)

# The real consumer: three.js's GLTFLoader in Node (the copy the build installs for the preview,
# tools/preview: MIEN_PREVIEW_NODE_DIR) loads the plain export of samples/hello.mien and the --rig
# export of an avatar the test builds, and plays their clips through an AnimationMixer
# (three_consumer.mjs); the rig outputs then go through the Khronos validator. Skipped (77) without
# node or the npm install. The rig outputs must have no warning either (validate.js --strict).
foreach(_mode plain rig)
  if(MIEN_NODE_EXECUTABLE)
    add_test(NAME gltf_three_${_mode}
      COMMAND ${MIEN_NODE_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/three_consumer.mjs ${_mode} $<TARGET_FILE:mien>
              ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/three_${_mode} ${MIEN_PREVIEW_NODE_DIR})
  else()
    add_test(NAME gltf_three_${_mode}
      COMMAND sh -c "echo 'SKIP: node is not installed (three.js GLTFLoader runs on node)'; exit 77")
  endif()
  set_tests_properties(gltf_three_${_mode} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)
endforeach()
set_tests_properties(gltf_three_rig PROPERTIES FIXTURES_SETUP gltf_rig_outputs)
if(MIEN_NODE_EXECUTABLE)
  add_test(NAME gltf_validate_rig
    COMMAND ${MIEN_NODE_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/validate.js --strict ${MIEN_GLTF_VALIDATOR_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/three_rig/animated.glb ${CMAKE_CURRENT_BINARY_DIR}/three_rig/animated.gltf)
else()
  add_test(NAME gltf_validate_rig
    COMMAND sh -c "echo 'SKIP: node is not installed (the Khronos glTF validator runs on node)'; exit 77")
endif()
set_tests_properties(gltf_validate_rig PROPERTIES FIXTURES_REQUIRED gltf_rig_outputs SKIP_RETURN_CODE 77 TIMEOUT 120)
