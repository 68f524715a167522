# Installs the SDK into a scratch prefix, builds examples/plugin_template and examples/flat_ground_depth
# against it out of tree, and loads and runs them with the installed command line.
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
# Every doc an installed header cites (docs/architecture.md, docs/conventions.md, docs/roles.md, ...)
# is installed beside the headers, in <prefix>/share/doc/trailscope (a citation names the
# repository's path; docs/ is that folder's root there).
file(GLOB_RECURSE installed_headers "${WORK_DIR}/prefix/include/trailscope/*.h")
set(cited_docs "")
foreach(h IN LISTS installed_headers)
  file(STRINGS "${h}" cites REGEX "[A-Za-z0-9_./-]+\\.md")
  foreach(line IN LISTS cites)
    string(REGEX MATCHALL "[A-Za-z0-9_./-]+\\.md" docs "${line}")
    foreach(d IN LISTS docs)
      string(REGEX REPLACE "^(\\.\\./)*docs/" "" d "${d}")
      list(APPEND cited_docs "${d}")
    endforeach()
  endforeach()
endforeach()
list(REMOVE_DUPLICATES cited_docs)
list(LENGTH cited_docs n_cited)
if(n_cited LESS 3)  # architecture.md, conventions.md and roles.md at least: the scan itself works
  message(FATAL_ERROR "the installed headers cite only ${n_cited} docs (${cited_docs})")
endif()
foreach(d IN LISTS cited_docs)
  if(NOT EXISTS "${WORK_DIR}/prefix/share/doc/trailscope/${d}")
    message(FATAL_ERROR "an installed header cites ${d}, which the install lacks "
            "(expected ${WORK_DIR}/prefix/share/doc/trailscope/${d})")
  endif()
endforeach()
message(STATUS "the ${n_cited} docs the installed headers cite are installed: ${cited_docs}")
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

# The second example, a minimal depth source (examples/flat_ground_depth), built out of tree the same
# way, with its harness test, then swapped into configs/paper.yaml by changing the depth node's
# plugin: line and its params: block only (README, "Writing a depth source").
run(${CMAKE_COMMAND} -S "${SOURCE_DIR}/examples/flat_ground_depth" -B "${WORK_DIR}/flat"
    -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix -DCMAKE_BUILD_TYPE=Release)
run(${CMAKE_COMMAND} --build "${WORK_DIR}/flat" -j2)
if(NOT EXISTS "${WORK_DIR}/flat/flat_ground_depth_test")
  message(FATAL_ERROR "the depth example's harness test was not built (GoogleTest not found?)")
endif()
run("${WORK_DIR}/flat/flat_ground_depth_test")
file(READ "${SOURCE_DIR}/configs/paper.yaml" paper)
set(swapped "${paper}")
string(REPLACE "    plugin: depth_lsd\n" "    plugin: flat_ground_depth\n" swapped "${swapped}")
string(REPLACE "    params: { initialization: two_view }\n"
               "    params: { camera_height_m: 2.5, pitch_deg: 24 }\n" swapped "${swapped}")
string(REGEX MATCHALL "\n    (plugin|params): [^\n]*" before "${paper}")
string(REGEX MATCHALL "\n    (plugin|params): [^\n]*" after "${swapped}")
list(REMOVE_ITEM after ${before})
list(LENGTH after changed)
if(NOT changed EQUAL 2)  # exactly the depth node's plugin: and params: lines
  message(FATAL_ERROR "configs/paper.yaml's depth node no longer has the lines 'plugin: depth_lsd' "
          "and 'params: { initialization: two_view }' this test swaps:\n${after}")
endif()
file(WRITE "${WORK_DIR}/paper_flat_ground.yaml" "${swapped}")
# A 30-frame trailsim flight (its camera 2.5 m up, pitched 24 degrees down: trailsim's defaults,
# which the swapped params state; the node reads no ground truth).
set(frames 30)
run("${BUILD_DIR}/bin/trailscope-sim" --scenario straight --frames ${frames} --seed 1 --size 320x240
    --output "${WORK_DIR}/seq")
run("${WORK_DIR}/prefix/bin/trailscope" validate "${WORK_DIR}/paper_flat_ground.yaml"
    --plugin-path "${WORK_DIR}/flat" --input "${WORK_DIR}/seq")
run("${WORK_DIR}/prefix/bin/trailscope" run "${WORK_DIR}/paper_flat_ground.yaml" --plugin-path
    "${WORK_DIR}/flat" --input "${WORK_DIR}/seq" --output "${WORK_DIR}/flat_run" --quiet
    --set out.overlay=false)
# ground_ransac finds a valid plane, fresh on its frame (age 0), on at least half the frames, and it
# is the modelled one: pitch within 2 degrees of 24.
file(STRINGS "${WORK_DIR}/flat_run/frames.jsonl" lines)
set(valid 0)
set(pitch_ok 0)
foreach(line IN LISTS lines)
  string(JSON ground ERROR_VARIABLE no_ground GET "${line}" ground)
  if(no_ground OR ground STREQUAL "null" OR ground STREQUAL "")
    continue()
  endif()
  string(JSON ok GET "${ground}" valid)
  string(JSON age GET "${ground}" age_frames)
  if(ok AND age EQUAL 0)
    math(EXPR valid "${valid} + 1")
    string(JSON pitch GET "${ground}" pitch_rad)
    if(pitch GREATER 0.3840 AND pitch LESS 0.4538)  # 22 and 26 degrees
      math(EXPR pitch_ok "${pitch_ok} + 1")
    endif()
  endif()
endforeach()
list(LENGTH lines total)
math(EXPR half "${frames} / 2")
message(STATUS "flat_ground_depth in paper.yaml: ${valid} of ${total} frames with a valid fresh "
        "ground plane, ${pitch_ok} of them with pitch 22-26 degrees")
if(NOT total EQUAL frames OR valid LESS half OR NOT pitch_ok EQUAL valid)
  message(FATAL_ERROR "flat_ground_depth swapped into paper.yaml: ${valid} valid ground planes "
          "(${pitch_ok} at the modelled pitch) in ${total} frames; expected at least ${half} of ${frames}")
endif()
message(STATUS "template plugin and depth example built against the installed SDK and run: ok")
