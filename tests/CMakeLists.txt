# Framework tests; each component's own tests are added by that component's CMakeLists.txt.
add_subdirectory(framework)
# Whole-graph integration tests against trailsim ground truth.
add_subdirectory(integration)
# libFuzzer harnesses (clang ASan+UBSan tree only, cmake/Sanitizers.cmake).
if(TRAILSCOPE_FUZZ)
  add_subdirectory(fuzz)
endif()
