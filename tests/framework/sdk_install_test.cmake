# Installs the SDK into a scratch prefix, builds examples/plugin_template against it out of tree, and
# loads the result with the installed command line.
file(REMOVE_RECURSE "${WORK_DIR}")
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  set(LAST_OUTPUT "${out}${err}" PARENT_SCOPE)
endfunction()
run(${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${WORK_DIR}/prefix")
foreach(f include/trailscope/plugin.h include/trailscope/packets.h
          include/trailscope/types/tracking_state.h lib/cmake/trailscope/trailscopeConfig.cmake
          lib/cmake/trailscope/TrailscopePlugin.cmake bin/trailscope
          include/trailscope/testing/node_harness.h)
  if(NOT EXISTS "${WORK_DIR}/prefix/${f}")
    message(FATAL_ERROR "the install lacks ${f}")
  endif()
endforeach()
run(${CMAKE_COMMAND} -S "${SOURCE_DIR}/examples/plugin_template" -B "${WORK_DIR}/build"
    -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix -DCMAKE_BUILD_TYPE=Release)
run(${CMAKE_COMMAND} --build "${WORK_DIR}/build" -j2)
# The template's own test links the installed node harness (trailscope::testing) and passes.
if(NOT EXISTS "${WORK_DIR}/build/brightest_column_test")
  message(FATAL_ERROR "the template's harness test was not built (GoogleTest not found?)")
endif()
run("${WORK_DIR}/build/brightest_column_test")
run("${WORK_DIR}/prefix/bin/trailscope" inspect brightest_column --plugin-path "${WORK_DIR}/build")
if(NOT LAST_OUTPUT MATCHES "node class brightest_column")
  message(FATAL_ERROR "the template plugin did not load:\n${LAST_OUTPUT}")
endif()
# And it runs in a graph with the installed built-ins.
file(WRITE "${WORK_DIR}/frames/000.png" "")
run("${WORK_DIR}/prefix/bin/trailscope" validate "${SOURCE_DIR}/examples/plugin_template/graph.yaml"
    --plugin-path "${WORK_DIR}/build" --input "${WORK_DIR}/frames")
message(STATUS "template plugin built against the installed SDK and loaded: ok")
