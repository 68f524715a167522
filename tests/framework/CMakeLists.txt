set(TEST_PLUGIN_DIR "${CMAKE_CURRENT_BINARY_DIR}/test_plugins")

# The good test plugin and the deliberately broken ones (one defect each).
add_library(trailscope_test_nodes MODULE plugins/test_nodes.cpp)
set_target_properties(trailscope_test_nodes PROPERTIES PREFIX lib OUTPUT_NAME trailscope_test_nodes
                      LIBRARY_OUTPUT_DIRECTORY "${TEST_PLUGIN_DIR}" CXX_VISIBILITY_PRESET hidden)
target_link_libraries(trailscope_test_nodes PRIVATE trailscope_core opencv_imgproc)
set(broken_plugins "")
foreach(kind_name 1:bad_abi 2:new_minor 3:bad_fingerprint 4:no_symbol 5:throw_create 7:old_string_abi
        8:undefined_symbol 9:short_descriptor 10:short_node_class)
  string(REPLACE ":" ";" parts ${kind_name})
  list(GET parts 0 kind)
  list(GET parts 1 name)
  add_library(trailscope_broken_${name} MODULE plugins/broken_plugin.cpp)
  set_target_properties(trailscope_broken_${name} PROPERTIES PREFIX lib OUTPUT_NAME trailscope_${name}
                        LIBRARY_OUTPUT_DIRECTORY "${TEST_PLUGIN_DIR}/broken" CXX_VISIBILITY_PRESET hidden)
  target_compile_definitions(trailscope_broken_${name} PRIVATE BROKEN_KIND=${kind} PLUGIN_NAME=${name})
  target_link_libraries(trailscope_broken_${name} PRIVATE trailscope_core)
  list(APPEND broken_plugins trailscope_broken_${name})
endforeach()
# Built with the old libstdc++ string ABI: dlopen(RTLD_NOW) fails on a mangled symbol the host
# lacks, and the refusal must name the ABI difference instead (issue 17).
target_compile_definitions(trailscope_broken_old_string_abi PRIVATE _GLIBCXX_USE_CXX11_ABI=0)
# A plugin whose static initialiser crashes, in a folder of its own: only the command line (which
# probes every file in a child process) is pointed at it.
add_library(trailscope_broken_crash_init MODULE plugins/broken_plugin.cpp)
set_target_properties(trailscope_broken_crash_init PROPERTIES PREFIX lib OUTPUT_NAME trailscope_crash_init
                      LIBRARY_OUTPUT_DIRECTORY "${TEST_PLUGIN_DIR}/crashing" CXX_VISIBILITY_PRESET hidden)
target_compile_definitions(trailscope_broken_crash_init PRIVATE BROKEN_KIND=6 PLUGIN_NAME=crash_init)
target_link_libraries(trailscope_broken_crash_init PRIVATE trailscope_core)
list(APPEND broken_plugins trailscope_broken_crash_init)
# Plugins built against frozen copies of earlier SDKs' plugin.h (frozen_sdk/README.md): the copy's
# folder comes before the framework's headers on the include path.
foreach(spec abi_1_0:abi_1_0:RESOLVED abi_1_0_unresolved:abi_1_0:UNRESOLVED abi_2_0:abi_2_0:RESOLVED
         abi_3_0:abi_3_0:RESOLVED)
  string(REPLACE ":" ";" parts "${spec}")
  list(GET parts 0 name)
  list(GET parts 1 headers)
  list(GET parts 2 define)
  add_library(trailscope_frozen_${name} MODULE plugins/versioned_plugin.cpp)
  set_target_properties(trailscope_frozen_${name} PROPERTIES PREFIX lib OUTPUT_NAME trailscope_${name}
                        LIBRARY_OUTPUT_DIRECTORY "${TEST_PLUGIN_DIR}/frozen_sdk" CXX_VISIBILITY_PRESET hidden)
  target_include_directories(trailscope_frozen_${name} BEFORE PRIVATE
                             ${CMAKE_CURRENT_SOURCE_DIR}/frozen_sdk/${headers})
  target_compile_definitions(trailscope_frozen_${name} PRIVATE PLUGIN_NAME=${name} ${define})
  target_link_libraries(trailscope_frozen_${name} PRIVATE trailscope_core)
  list(APPEND broken_plugins trailscope_frozen_${name})
endforeach()

set(framework_tests back_edge_test camera_test graph_validation_test loader_test replay_test realtime_test bad_input_test cli_test option_binder_test reliability_test
    packet_check_test)
foreach(t ${framework_tests})
  add_executable(${t} ${t}.cpp)
  target_link_libraries(${t} PRIVATE trailscope_core trailscope_records trailscope_test_common opencv_imgcodecs opencv_videoio opencv_imgproc opencv_calib3d)
  target_compile_definitions(${t} PRIVATE TEST_PLUGIN_DIR="${TEST_PLUGIN_DIR}"
                             TRAILSCOPE_EXE="$<TARGET_FILE:trailscope>")
  add_dependencies(${t} trailscope_test_nodes ${broken_plugins})
  # Only these run the command line (and so need it and the plugins built).
  if(t STREQUAL cli_test OR t STREQUAL reliability_test)
    add_dependencies(${t} trailscope)
  endif()
  gtest_discover_tests(${t} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS framework)
endforeach()

# sink_run's writer thread and queue (issue 16).
add_executable(sink_run_test sink_run_test.cpp)
target_link_libraries(sink_run_test PRIVATE trailscope_core trailscope::testing trailscope_test_common opencv_imgcodecs
                      opencv_imgproc opencv_videoio)
target_compile_definitions(sink_run_test PRIVATE TEST_PLUGIN_DIR="${TEST_PLUGIN_DIR}")
gtest_discover_tests(sink_run_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS framework)

# The node harness, as plugin authors link it (trailscope::testing).
add_executable(node_harness_test node_harness_test.cpp)
target_link_libraries(node_harness_test PRIVATE trailscope::testing trailscope_test_common)
target_compile_definitions(node_harness_test PRIVATE TEST_PLUGIN_DIR="${TEST_PLUGIN_DIR}")
add_dependencies(node_harness_test trailscope_test_nodes ${broken_plugins})
gtest_discover_tests(node_harness_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS framework)

# Typed ports: a packet of the wrong type on a typed port does not compile. The object is not built
# with the tree, nor listed in compile_commands.json (clang-tidy would report its error); the test
# builds it and expects the failure with static_assert's reason.
add_library(typed_port_mismatch OBJECT EXCLUDE_FROM_ALL typed_port_mismatch.cpp)
set_target_properties(typed_port_mismatch PROPERTIES EXPORT_COMPILE_COMMANDS OFF)
target_link_libraries(typed_port_mismatch PRIVATE trailscope_core)
add_test(NAME typed_port_mismatch_does_not_compile
         COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target typed_port_mismatch)
set_tests_properties(typed_port_mismatch_does_not_compile PROPERTIES LABELS framework
                     PASS_REGULAR_EXPRESSION "the packet's type is not the port's")

# The PNG decoder is private to the core library: its test builds it in.
add_executable(png_decoder_test png_decoder_test.cpp ${PROJECT_SOURCE_DIR}/framework/src/builtin/png_decoder.cpp)
target_include_directories(png_decoder_test PRIVATE ${LIBDEFLATE_INCLUDE_DIR})
target_link_libraries(png_decoder_test PRIVATE trailscope_test_common opencv_imgcodecs opencv_imgproc opencv_core ${LIBDEFLATE_LIBRARY})
gtest_discover_tests(png_decoder_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS framework)

# The SDK as a third-party author sees it: install, then build examples/plugin_template out of tree
# against the installed package, and load it with the installed command line.
add_test(NAME sdk_install_and_template_plugin
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DBUILD_DIR=${PROJECT_BINARY_DIR}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/sdk_test -P ${CMAKE_CURRENT_SOURCE_DIR}/sdk_install_test.cmake)
set_tests_properties(sdk_install_and_template_plugin PROPERTIES LABELS framework TIMEOUT 600)
# The packet check's test drives the node harness too.
target_link_libraries(packet_check_test PRIVATE trailscope::testing)
