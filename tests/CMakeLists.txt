# Framework tests; each component's own tests are added by that component's CMakeLists.txt.
add_subdirectory(framework)
# Whole-graph integration tests against trailsim ground truth.
add_subdirectory(integration)
# libFuzzer harnesses (clang ASan+UBSan tree only, cmake/Sanitizers.cmake).
if(TRAILSCOPE_FUZZ)
  add_subdirectory(fuzz)
endif()

# Every run a test makes, in-process or through `trailscope`, checks the packets its nodes emit
# (issue 17: --check-packets "on in the tests"; framework/include/trailscope/host/packet_check.h).
# ctest reads this file before it runs any test, so the variable reaches every test process.
file(WRITE "${CMAKE_BINARY_DIR}/check_packets_in_tests.cmake" "set(ENV{TRAILSCOPE_CHECK_PACKETS} 1)\n")
set_property(DIRECTORY "${PROJECT_SOURCE_DIR}" APPEND PROPERTY TEST_INCLUDE_FILES
             "${CMAKE_BINARY_DIR}/check_packets_in_tests.cmake")

# The walls between the layers (docs/architecture.md, "Walls"): the #include lines of the tree, and
# the core library holding nothing of tools/eval (it writes run files through libs/records).
add_test(NAME walls COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check_walls.sh ${PROJECT_SOURCE_DIR})
add_test(NAME walls_core_links_no_eval
         COMMAND sh -c "! nm -C \"$1\" | grep 'trailscope::eval::'" sh $<TARGET_FILE:trailscope_core>)
set_tests_properties(walls walls_core_links_no_eval PROPERTIES LABELS framework)
