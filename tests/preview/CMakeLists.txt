# Preview page tests (docs/preview-bundle.md). preview_assemble checks the page assembly contract
# with node alone; preview_page drives the assembled page in headless Chromium (SwiftShader) and
# is skipped (77) without chromium, node or npm. The npm packages pinned by
# tools/preview/package-lock.json are installed with `npm ci` into MIEN_PREVIEW_NODE_DIR.
# MIEN_PREVIEW_NODE_DIR is the build's own npm ci (tools/preview/CMakeLists.txt).
set(_run ${CMAKE_CURRENT_SOURCE_DIR}/run.sh)

add_test(NAME preview_assemble
  COMMAND sh ${_run} ${MIEN_PREVIEW_NODE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/assemble.test.mjs)
add_test(NAME preview_page
  COMMAND sh ${_run} ${MIEN_PREVIEW_NODE_DIR} --browser ${CMAKE_CURRENT_SOURCE_DIR}/page.test.mjs)
# RESOURCE_LOCK: one npm ci into the shared folder at a time, and one Chromium on a 2-core machine.
set_tests_properties(preview_assemble preview_page PROPERTIES
  SKIP_RETURN_CODE 77 RESOURCE_LOCK mien_preview_node)
set_tests_properties(preview_assemble PROPERTIES TIMEOUT 60)
# COST: the Chromium tests hold one lock and take two minutes between them, so they start first
# under `ctest -j` while the other core runs the rest (ctest has no timings on a clean tree).
set_tests_properties(preview_page PROPERTIES TIMEOUT 900 COST 100)

if(MIEN_BUILD_RUNTIME)
  # The bundle writer and the page assembly in C++ (mien_preview).
  add_executable(preview_tests bundle_test.cpp)
  target_link_libraries(preview_tests PRIVATE mien_preview GTest::gtest GTest::gtest_main)
  gtest_discover_tests(preview_tests DISCOVERY_TIMEOUT 60)
  # `mien preview`'s page against the reference assembler (node; skipped without it or three.js).
  add_test(NAME preview_cpp_assemble
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cpp_assemble.sh $<TARGET_FILE:mien> ${MIEN_PREVIEW_NODE_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(preview_cpp_assemble PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)
endif()
if(MIEN_BUILD_RUNTIME)
  # `mien preview --serve` (loopback, paths, reload, SIGINT, a taken port); needs three.js only.
  add_test(NAME preview_serve
    COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/serve_test.py $<TARGET_FILE:mien>
            ${MIEN_PREVIEW_NODE_DIR}/node_modules/three ${PROJECT_SOURCE_DIR}/stdlib)
  set_tests_properties(preview_serve PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()
if(MIEN_BUILD_RUNTIME)
  # Pages `mien` makes, in headless Chromium: a script on the default head (preview_mien_page), and
  # `--inspect`, a model's units on a synthetic head against true shapes (preview_inspect_page),
  # and `--video` read back by ffprobe, ffmpeg and Chromium (preview_video).
  foreach(_case mien_page:mien_preview inspect_page:mien_inspect video:mien_video)
    string(REPLACE ":" ";" _case "${_case}")
    list(GET _case 0 _name)
    list(GET _case 1 _script)
    add_test(NAME preview_${_name}
      COMMAND sh ${_run} ${MIEN_PREVIEW_NODE_DIR} --browser ${CMAKE_CURRENT_SOURCE_DIR}/${_script}.test.mjs)
    set_tests_properties(preview_${_name} PROPERTIES SKIP_RETURN_CODE 77 RESOURCE_LOCK mien_preview_node
      TIMEOUT 900 COST 90 ENVIRONMENT "MIEN_BIN=$<TARGET_FILE:mien>")
  endforeach()
endif()
