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
# Plugin authors get the SDK's headers only, not the host's (runner, registry, log level).
if(EXISTS "${WORK_DIR}/prefix/include/trailscope/host")
  message(FATAL_ERROR "the install ships the host's headers (include/trailscope/host)")
endif()
run(${CMAKE_COMMAND} -S "${SOURCE_DIR}/examples/plugin_template" -B "${WORK_DIR}/build"
    -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix -DCMAKE_BUILD_TYPE=Release)
run(${CMAKE_COMMAND} --build "${WORK_DIR}/build" -j2)
# The template's own test links the installed node harness (trailscope::testing) and passes.
if(NOT EXISTS "${WORK_DIR}/build/brightest_column_test")
  message(FATAL_ERROR "the template's harness test was not built (GoogleTest not found?)")
endif()
run("${WORK_DIR}/build/brightest_column_test")
run("${WORK_DIR}/prefix/bin/trailscope" inspect brightest_column --plugin-path "${WORK_DIR}/build")
if(NOT LAST_OUTPUT MATCHES "node class brightest_column" OR
   NOT LAST_OUTPUT MATCHES "description: toy detector: the brightest band of the lower half")
  message(FATAL_ERROR "the template plugin did not load with its description:\n${LAST_OUTPUT}")
endif()
# A plugin of the previous ABI major is refused by the installed trailscope with the fix: rebuild
# against this SDK, whose CMake package it names.
execute_process(COMMAND "${WORK_DIR}/prefix/bin/trailscope" inspect abi_1_0 --plugin-path
                        "${BUILD_DIR}/tests/framework/test_plugins/frozen_sdk"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT "${out}${err}" MATCHES
   "ABI major 1 differs from the host's [0-9]+ \\(the plugin was built against an older SDK\\): rebuild the plugin against this SDK, trailscope ABI [0-9.]+ \\(cmake -Dtrailscope_DIR=${WORK_DIR}/prefix/lib/cmake/trailscope\\)")
  message(FATAL_ERROR "an ABI 1 plugin was not refused with the fix (${rc}):\n${out}\n${err}")
endif()
# And it runs in a graph with the installed built-ins.
file(WRITE "${WORK_DIR}/frames/000.png" "")
run("${WORK_DIR}/prefix/bin/trailscope" validate "${SOURCE_DIR}/examples/plugin_template/graph.yaml"
    --plugin-path "${WORK_DIR}/build" --input "${WORK_DIR}/frames")
# trailscope_add_plugin(... INSTALL): the template installs into the installed trailscope's plugin
# folder, where that trailscope finds it without --plugin-path.
# (Checked before installing: a wrong absolute destination would write outside the scratch prefix.)
file(READ "${WORK_DIR}/build/cmake_install.cmake" install_script)
string(FIND "${install_script}" "\"${WORK_DIR}/prefix/lib/trailscope/plugins\"" at)
if(at EQUAL -1)
  message(FATAL_ERROR "trailscope_add_plugin(... INSTALL) does not aim at ${WORK_DIR}/prefix/lib/trailscope/plugins")
endif()
run(${CMAKE_COMMAND} --install "${WORK_DIR}/build")
if(NOT EXISTS "${WORK_DIR}/prefix/lib/trailscope/plugins/libtrailscope_brightest_column.so")
  message(FATAL_ERROR "trailscope_add_plugin(... INSTALL) did not install into the plugin folder")
endif()
run("${WORK_DIR}/prefix/bin/trailscope" inspect brightest_column)
# The installed trailscope never searches the build tree it was installed from: every plugin it
# lists is the installed copy, and none is refused (exit 0).
run("${WORK_DIR}/prefix/bin/trailscope" plugins)
string(FIND "${LAST_OUTPUT}" "${BUILD_DIR}/plugins" at)
if(NOT at EQUAL -1)
  message(FATAL_ERROR "the installed trailscope searches the build tree:\n${LAST_OUTPUT}")
endif()
if(NOT LAST_OUTPUT MATCHES "validator [^\n]*\\(${WORK_DIR}/prefix/lib/trailscope/plugins/libtrailscope_validator.so\\)")
  message(FATAL_ERROR "the installed trailscope does not list its own validator:\n${LAST_OUTPUT}")
endif()
# Another C++ standard is refused by trailscope_add_plugin with the reason, not silently pinned.
execute_process(COMMAND ${CMAKE_COMMAND} -S "${SOURCE_DIR}/examples/plugin_template" -B "${WORK_DIR}/build20"
                -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix -DCMAKE_CXX_STANDARD=20
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
string(REGEX REPLACE "[ \n]+" " " flat "${out}${err}")  # CMake wraps its error messages
if(rc EQUAL 0 OR NOT flat MATCHES "CMAKE_CXX_STANDARD is 20, but a trailscope plugin is built as C\\+\\+17")
  message(FATAL_ERROR "CMAKE_CXX_STANDARD=20 was not refused with its reason (${rc}):\n${out}\n${err}")
endif()
message(STATUS "template plugin built against the installed SDK and loaded: ok")
